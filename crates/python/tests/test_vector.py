"""The vector environment: each of its environments is `Navigate-v0` bit for bit (against a
Gymnasium `SyncVectorEnv` of it, restarts included), the same on any number of threads,
Gymnasium's vector API (spaces, `make_vec`, next-step autoreset, its vector wrappers),
reproducible seeds, and bad input as `ValueError`."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode, SyncVectorEnv
from gymnasium.vector.utils import batch_space

import gatebot
from gatebot.vector import NavigateVectorEnv

ENV_ID = "gatebot/Navigate-v0"
# the worlds of the environments, and each one's policy: random motions, the hand-coded
# controller's (reaches), or rotating in place (truncated at MaxSteps)
WORLDS = ["concave", "convex", "convex", "complex", "open4", "concave"]
POLICIES = ["random", "handcoded", "handcoded", "random", "rotate", "random"]


def actions_of(rng, states):
    """Each environment's action for the state it senses, by its policy."""
    handcoded = gatebot.Controller.handcoded()
    out = []
    for policy, state in zip(POLICIES, states):
        if policy == "handcoded":
            out.append(handcoded.motion(int(state)))
        elif policy == "rotate":
            out.append(3)
        else:
            out.append(int(rng.integers(8)))
    return np.array(out)


def same_info(vector, sync, single_keys=("leg", "state", "distance", "steps")):
    for key in single_keys:
        assert np.array_equal(vector[key], sync[key]), key
        assert np.array_equal(vector[f"_{key}"], sync[f"_{key}"]), key
    poses = np.array([p if p is not None else (0.0, 0.0, 0.0) for p in sync["pose"]], dtype=float)
    assert np.array_equal(vector["pose"][sync["_pose"]], poses[sync["_pose"]])
    for key in ("reached", "hit"):
        assert (key in vector) == (key in sync)
        if key in sync:
            assert np.array_equal(vector[f"_{key}"], sync[f"_{key}"]), key
            mask = sync[f"_{key}"]
            assert np.array_equal(vector[key][mask], sync[key][mask]), key


@pytest.mark.parametrize("observation", ["multibinary", "discrete"])
def test_each_environment_is_navigate_v0_bit_for_bit_across_restarts(observation):
    n = len(WORLDS)
    vector = NavigateVectorEnv(n, world=WORLDS, observation=observation)
    sync = SyncVectorEnv([lambda w=w: gym.make(ENV_ID, world=w, observation=observation) for w in WORLDS])
    obs, info = vector.reset(seed=11)
    sync_obs, sync_info = sync.reset(seed=11)
    assert obs.dtype == sync_obs.dtype and np.array_equal(obs, sync_obs)
    same_info(info, sync_info)
    rng = np.random.default_rng(5)
    ends = {"reached": 0, "hit": 0, "truncated": 0}
    for _ in range(1200):
        actions = actions_of(rng, info["state"])
        obs, rewards, terminated, truncated, info = vector.step(actions)
        sync_obs, sync_rewards, sync_terminated, sync_truncated, sync_info = sync.step(actions)
        assert np.array_equal(obs, sync_obs)
        assert rewards.dtype == np.float64 and np.array_equal(rewards, sync_rewards)
        assert np.array_equal(terminated, sync_terminated) and np.array_equal(truncated, sync_truncated)
        same_info(info, sync_info)
        ends["reached"] += int(info["reached"].sum())
        ends["hit"] += int(info["hit"].sum())
        ends["truncated"] += int(truncated.sum())
    assert min(ends.values()) > 0, ends


def test_results_are_the_same_on_any_number_of_threads():
    # 1024 robots are stepped in parallel; the first two are also stepped alone, in a vector
    # environment of two (the same seeds: 3 and 4), whose step is the caller's thread's
    runs = []
    for threads in (1, 2):
        env = NavigateVectorEnv(1024, world=["concave", "complex"] * 512, seed=3, threads=threads)
        alone = NavigateVectorEnv(2, world=["concave", "complex"], seed=3)
        env.reset()
        alone.reset()
        rng = np.random.default_rng(0)
        total = np.zeros(1024)
        for _ in range(150):
            actions = rng.integers(8, size=1024)
            obs, rewards, terminated, truncated, info = env.step(actions)
            alone_obs, alone_rewards, *_ = alone.step(actions[:2])
            assert np.array_equal(obs[:2], alone_obs) and np.array_equal(rewards[:2], alone_rewards)
            total += rewards
        runs.append((obs, total, info["steps"], info["pose"]))
    for a, b in zip(*runs):
        assert np.array_equal(a, b)


def test_make_vec_makes_it_with_next_step_autoreset():
    env = gym.make_vec(ENV_ID, num_envs=3, vectorization_mode="vector_entry_point", world="convex")
    assert isinstance(env.unwrapped, NavigateVectorEnv) and env.num_envs == 3
    assert isinstance(gym.make_vec(ENV_ID, num_envs=2).unwrapped, NavigateVectorEnv)
    assert env.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    single = gym.make(ENV_ID, world="convex")
    assert env.single_observation_space == single.observation_space
    assert env.single_action_space == single.action_space
    assert env.observation_space == batch_space(single.observation_space, 3)
    assert env.action_space == batch_space(single.action_space, 3)
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    env.action_space.seed(0)
    for _ in range(20):
        obs, rewards, terminated, truncated, _ = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs)
        assert rewards.shape == terminated.shape == truncated.shape == (3,)


def test_gymnasiums_vector_wrappers_count_its_episodes():
    env = gym.wrappers.vector.RecordEpisodeStatistics(NavigateVectorEnv(4, world="open4", seed=2))
    env.reset()
    returns = np.zeros(4)
    for step in range(1, 402):
        _, rewards, _, truncated, info = env.step(np.full(4, 3))
        returns += rewards
        assert truncated.all() == (step == 400)
    # the 401st step restarted every environment; the episodes were counted at the 400th
    assert env.episode_count == 4
    listed = gym.wrappers.vector.DictInfoToList(NavigateVectorEnv(2, seed=1))
    _, infos = listed.reset()
    assert len(infos) == 2 and set(infos[0]) >= {"leg", "state", "distance", "steps", "pose"}


def test_seeds_are_reproducible_and_documented():
    a = NavigateVectorEnv(5, seed=7)
    b = NavigateVectorEnv(5)
    first_a, first_b = a.reset(), b.reset(seed=7)
    assert np.array_equal(first_a[1]["leg"], first_b[1]["leg"])
    singles = [gatebot.NavigateEnv().reset(seed=7 + i)[1]["leg"] for i in range(5)]
    assert first_a[1]["leg"].tolist() == singles
    listed = NavigateVectorEnv(5).reset(seed=[7 + i for i in range(5)])
    assert np.array_equal(listed[1]["leg"], first_a[1]["leg"])
    # the legs drawn at later resets are the single environment's too
    single = gatebot.NavigateEnv()
    single.reset(seed=7)
    later = [single.reset()[1]["leg"] for _ in range(70)]
    assert [int(a.reset()[1]["leg"][0]) for _ in range(70)] == later


def test_options_choose_legs_and_reset_mask_resets_some():
    env = NavigateVectorEnv(3, world="convex", seed=1)
    _, info = env.reset(options={"leg": 5})
    assert info["leg"].tolist() == [5, 5, 5]
    _, info = env.reset(options={"leg": np.array([0, 1, 2])})
    assert info["leg"].tolist() == [0, 1, 2]
    env.step(np.array([0, 0, 0]))
    _, info = env.reset(options={"leg": 9, "reset_mask": np.array([False, True, False])})
    assert info["leg"].tolist()[1] == 9 and info["_leg"].tolist() == [False, True, False]
    assert info["steps"].tolist()[1] == 0


@pytest.mark.parametrize(
    "call,message",
    [
        (lambda env: env.step(np.zeros(2, dtype=np.int64)), r"^actions: shape \(2,\), expected \(3,\)$"),
        (lambda env: env.step(np.zeros((3, 1), dtype=np.int64)), r"^actions: shape \(3, 1\)"),
        (lambda env: env.step(np.zeros(3)), r"^actions: dtype float64 is not an integer dtype"),
        (lambda env: env.step(np.array([True, False, True])), r"^actions: dtype bool"),
        (lambda env: env.step(np.array([0, 8, 1])), r"^actions\[1\]: 8 is not a motion code"),
        (lambda env: env.step(np.array([0, 1, -1], dtype=np.int8)), r"^actions\[2\]: -1 is not a motion code"),
        (lambda env: env.reset(options={"leg": 64}), r"^options.leg: 64 is not in 0..64$"),
        (lambda env: env.reset(options={"reset_mask": np.zeros(3, dtype=bool)}), r"^options.reset_mask"),
    ],
)
def test_bad_input_raises_value_error_with_one_line(call, message):
    env = NavigateVectorEnv(3, seed=0)
    env.reset()
    with pytest.raises(ValueError, match=message) as raised:
        call(env)
    assert "\n" not in str(raised.value)


@pytest.mark.parametrize(
    "kwargs,message",
    [
        ({"num_envs": 0}, r"^num_envs: must be at least 1, found 0$"),
        ({"num_envs": -2}, r"^num_envs: must be at least 1"),
        ({"num_envs": 2.0}, r"^num_envs: 2.0 is not an integer$"),
        ({"num_envs": 2, "world": ["convex"]}, r"^world: 1 worlds given for 2 environments$"),
        ({"num_envs": 2, "observation": "image"}, r"^observation"),
        ({"num_envs": 2, "world": "nowhere"}, r"^world nowhere: no such built-in world"),
    ],
)
def test_bad_construction_raises_value_error_with_one_line(kwargs, message):
    with pytest.raises(ValueError, match=message) as raised:
        NavigateVectorEnv(**kwargs)
    assert "\n" not in str(raised.value)


def test_step_before_reset_raises():
    with pytest.raises(RuntimeError, match="step before reset"):
        NavigateVectorEnv(2).step(np.zeros(2, dtype=np.int64))
