"""The Gymnasium environment ``gatebot/Navigate-v0``: one leg of the paper's task per episode.

The robot of Keymeulen et al. (1998) in a gatebot world, driven by the agent's choice of the
paper's eight motions. The paper frames learning it as "an associative delayed reinforcement
problem" (§4) over 256 input states and 8 motions; this is that problem, step by step.

* **Observation**: the 8 input bits the EHW reads (``MultiBinary(8)``; bit i is input xi of
  SPEC §2: IR sensors L, FL, F, FR, R, B as bits 0–5, the target's camera sector as bits
  6–7), or the input state as one number 0–255 with ``observation="discrete"``
  (``Discrete(256)``), the index a tabular learner wants.
* **Action**: ``Discrete(8)``, the paper's motions by code (``MOTIONS``).
* **Episode**: one leg, from the start (leg 0) or the k-th new position: ``reset(seed=...,
  options={"leg": k})``; without ``leg`` the leg is drawn from the environment's random
  generator (``seed`` makes it exact). ``terminated`` on a reach or a hit (a hit leaves the
  robot where it was, as in the simulator); ``truncated`` after ``Task.max_steps`` motions
  (400 by default), a reach on the last allowed motion counting as a reach.
* **Reward**, shaped from the paper's fitness terms (§6.2: reaches, distance to the target
  over EnvDim, steps over MaxSteps): each motion gives ``0.5 * (d_before - d_after) / EnvDim
  - 0.5 / MaxSteps``; a reach adds 1; a hit adds ``-0.5 * (MaxSteps - steps) / MaxSteps``
  (the paper counts a hit leg as taking all MaxSteps). A leg's return is therefore the
  paper's fitness of that leg as an episode, less ``1 - 0.5 * d_start / EnvDim``, which
  depends on the start alone: maximising the return maximises the paper's fitness.
* **Render**: ``render_mode="rgb_array"`` draws the world, the target and the robot's path so
  far (the trajectory figure of ``gatebot run``) as an (H, W, 3) uint8 array.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from gatebot._gatebot import MOTIONS, RESTARTS, Leg, Task, World

ENV_ID = "gatebot/Navigate-v0"


def as_world(world: str | World) -> World:
    """``world`` as a ``World``: a built-in name, TOML text or a file (text with a line break or
    an ``=``, or a name ending ``.toml``), or a ``World`` itself."""
    if isinstance(world, str):
        return World.from_toml(world) if ("\n" in world or "=" in world or world.endswith(".toml")) else World.builtin(world)
    return world


class NavigateEnv(gym.Env):
    """One leg of gatebot's navigation task per episode (see the module's documentation).

    ``world`` is a built-in name, TOML text or a file, or a ``gatebot.World``; ``config`` a run
    configuration (TOML text or a file) whose ``[model]`` changes the robot;
    ``observation`` is ``"multibinary"`` (default) or ``"discrete"``; ``render_scale`` the
    pixels per figure unit of ``rgb_array``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(
        self,
        world: str | World = "concave",
        observation: str = "multibinary",
        render_mode: str | None = None,
        config: str | None = None,
        render_scale: float = 1.0,
    ):
        world = as_world(world)
        if observation not in ("multibinary", "discrete"):
            raise ValueError(f"observation: {observation!r} is neither 'multibinary' nor 'discrete'")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode: {render_mode!r} is not one of {self.metadata['render_modes']}")
        self.world = world
        self.task = Task(world, config)
        self.max_steps = self.task.max_steps
        self.observation = observation
        self.render_mode = render_mode
        self.render_scale = render_scale
        self.action_space = spaces.Discrete(len(MOTIONS))
        self.observation_space = spaces.MultiBinary(8) if observation == "multibinary" else spaces.Discrete(256)
        self._leg: Leg | None = None
        self._distance = 0.0

    def _obs(self, state: int):
        if self.observation == "discrete":
            return int(state)
        return np.array([(state >> i) & 1 for i in range(8)], dtype=np.int8)

    def _info(self) -> dict[str, Any]:
        leg = self._leg
        return {"leg": self._leg_index, "state": leg.observe(), "distance": leg.distance, "steps": leg.steps, "pose": leg.pose}

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        options = options or {}
        if "leg" in options:
            leg = int(options["leg"])
            if not 0 <= leg < RESTARTS:
                raise ValueError(f"options.leg: {leg} is not in 0..{RESTARTS}")
        else:
            leg = int(self.np_random.integers(RESTARTS))
        self._leg_index = leg
        self._leg = Leg(self.task, leg)
        self._distance = self._leg.distance
        return self._obs(self._leg.observe()), self._info()

    def step(self, action):
        if self._leg is None:
            raise RuntimeError("step before reset")
        if not self.action_space.contains(action):
            raise ValueError(f"action: {action!r} is not a motion code (0-7)")
        leg = self._leg
        state, reached, hit = leg.step(int(action))
        env_dim = leg.env_dim
        reward = 0.5 * (self._distance - leg.distance) / env_dim - 0.5 / self.max_steps
        self._distance = leg.distance
        if reached:
            reward += 1.0
        if hit:
            reward -= 0.5 * (self.max_steps - leg.steps) / self.max_steps
        terminated = reached or hit
        truncated = not terminated and leg.steps >= self.max_steps
        info = self._info()
        info["reached"], info["hit"] = reached, hit
        return self._obs(state), float(reward), terminated, truncated, info

    def render(self):
        if self.render_mode != "rgb_array" or self._leg is None:
            return None
        return self._leg.render(self.render_scale)


def register_envs() -> None:
    """Registers ``gatebot/Navigate-v0`` with Gymnasium (done on ``import gatebot``), with
    ``gatebot.vector.NavigateVectorEnv`` as its vector entry point, the one
    ``gymnasium.make_vec`` takes by default."""
    if ENV_ID not in gym.registry:
        gym.register(id=ENV_ID, entry_point="gatebot.env:NavigateEnv", vector_entry_point="gatebot.vector:NavigateVectorEnv")
