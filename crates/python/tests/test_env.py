"""The Gymnasium environment: Gymnasium's own checker, its legs against the task's, exact
seeding, and the shaped reward against the paper's fitness."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import gatebot


@pytest.mark.parametrize("observation", ["multibinary", "discrete"])
def test_gymnasiums_checker_passes(observation):
    env = gym.make("gatebot/Navigate-v0", world="convex", observation=observation, render_mode="rgb_array")
    check_env(env.unwrapped)
    assert env.action_space == gym.spaces.Discrete(8)


def drive(env, controller, leg):
    """Leg ``leg`` driven with ``controller``'s motions: its return, end and steps."""
    obs, info = env.reset(options={"leg": leg})
    total, done = 0.0, False
    while not done:
        state = info["state"]
        assert env.unwrapped._obs(state).tolist() == obs.tolist()
        obs, reward, terminated, truncated, info = env.step(controller.motion(state))
        total += reward
        done = terminated or truncated
    return total, info, terminated


@pytest.mark.parametrize("path,world", [("controllers/evolved/concave-seed1.json", "concave"), ("controllers/evolved/convex-seed1.json", "complex")])
def test_a_controllers_legs_are_the_tasks(root, path, world):
    controller = gatebot.Controller.from_file(str(root / path))
    env = gym.make("gatebot/Navigate-v0", world=world)
    reached = [drive(env, controller, leg)[1]["reached"] for leg in range(gatebot.RESTARTS)]
    assert sum(reached) == gatebot.Task(gatebot.World.builtin(world)).evaluate(controller)["legs"]
    # leg 0 is the episode's first leg: a failure there ends the episode
    if not reached[0]:
        assert gatebot.Task(gatebot.World.builtin(world)).evaluate(controller)["reaches"] == 0


def test_return_is_the_papers_fitness_less_a_constant_of_the_start():
    env = gym.make("gatebot/Navigate-v0", world="concave")
    rng = np.random.default_rng(3)
    for leg in range(0, gatebot.RESTARTS, 9):
        controller = gatebot.Controller.from_bits(rng.random(gatebot.ARCHITECTURE_BITS) < 0.4)
        _, start = env.reset(options={"leg": leg})
        total, info, _ = drive(env, controller, leg)
        max_steps, env_dim = env.unwrapped.max_steps, env.unwrapped._leg.env_dim
        s = max_steps if info["hit"] else info["steps"]
        fitness = info["reached"] + 0.5 * (1 - info["distance"] / env_dim) + 0.5 * (1 - s / max_steps)
        assert total == pytest.approx(fitness - (1 - 0.5 * start["distance"] / env_dim), abs=1e-9)


def test_seeding_is_exact_and_truncation_is_at_max_steps():
    env = gym.make("gatebot/Navigate-v0", world="open4", observation="discrete")
    a = env.reset(seed=42)
    b = env.reset(seed=42)
    assert a[0] == b[0] and a[1] == b[1]
    # rotating in place never reaches, never hits: truncated at MaxSteps exactly
    env.reset(options={"leg": 0})
    for step in range(1, env.unwrapped.max_steps + 1):
        _, _, terminated, truncated, info = env.step(3)
        assert not terminated
        assert truncated == (step == env.unwrapped.max_steps)


def test_render_draws_the_world():
    env = gym.make("gatebot/Navigate-v0", world="convex", render_mode="rgb_array")
    env.reset(seed=1)
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    assert frame.min() < 100 and frame.max() == 255
    env.step(0)
    assert env.render().shape == frame.shape


def test_bad_options_raise():
    env = gym.make("gatebot/Navigate-v0", world="convex")
    with pytest.raises(ValueError, match="options.leg"):
        env.reset(options={"leg": 64})
    with pytest.raises(ValueError, match="observation"):
        gatebot.NavigateEnv(observation="image")
