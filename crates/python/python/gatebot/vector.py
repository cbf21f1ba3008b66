"""The vector environment of ``gatebot/Navigate-v0``: N robots stepped in one call, in Rust.

``NavigateVectorEnv(num_envs, world=..., seed=...)`` is a ``gymnasium.vector.VectorEnv`` of N
copies of ``Navigate-v0`` (``gatebot.env``): the same observations, rewards, terminations and
truncations, environment by environment and bit for bit (tested), with all N robots stepped by
one call into Rust (``gatebot.Legs``: on every core from 512 robots on, the same results on
any number of threads) and batched as NumPy arrays. ``gymnasium.make_vec("gatebot/Navigate-v0",
num_envs=N)`` makes one (``vectorization_mode="vector_entry_point"``, the default for this id).

* **Spaces**: ``single_observation_space`` and ``single_action_space`` are ``Navigate-v0``'s,
  ``observation_space`` and ``action_space`` their ``batch_space``: observations an (N, 8) int8
  array, or an (N,) int64 array with ``observation="discrete"``; actions an (N,) array of
  motion codes 0-7, of any integer dtype.
* **Autoreset**: Gymnasium 1.x's default, next-step (``metadata["autoreset_mode"]``): the step
  after environment i terminates or truncates restarts it instead, as ``SyncVectorEnv`` does:
  its action is ignored, its observation is the new leg's first, its reward 0, ``terminated``
  and ``truncated`` false.
* **Seeding**: environment i draws each leg as ``Navigate-v0`` does, from a numpy generator of
  its own. ``reset(seed=s)`` seeds environment i with ``s + i`` (as ``SyncVectorEnv`` does), a
  list of N seeds seeds each with its own (``None`` keeps its generator), and
  ``NavigateVectorEnv(..., seed=s)`` seeds them so for the first ``reset()``. Environment i's
  run, its restarts included, is therefore that of ``Navigate-v0`` after ``reset(seed=s + i)``,
  reset with no seed at each end. (The legs are drawn 64 at a time, which gives numpy's
  generator the same numbers as one at a time, so the generators run ahead of a single
  environment's.)
* **Worlds**: ``world`` is one world for all (a built-in name, TOML text or a file, or a
  ``gatebot.World``) or a list of N, one per environment.
* **Options**: ``reset(options={"leg": k})`` starts every environment at leg k (an int, or an
  array of N legs); ``options={"reset_mask": mask}`` resets only the environments of the (N,)
  bool array ``mask``, as in Gymnasium 1.x.
* **Info**: ``Navigate-v0``'s keys as arrays with Gymnasium's masks (``_key``): ``leg``,
  ``state``, ``distance``, ``steps``, ``pose`` (an (N, 3) float64 array: x, y, heading), and
  after a step ``reached`` and ``hit``, masked off for the environments restarted.
* **Bad input** (actions of the wrong shape or dtype, an action out of 0-7, ``num_envs`` below
  1, a list of worlds of the wrong length) raises ``ValueError`` with one line. No rendering.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from gatebot._gatebot import MOTIONS, RESTARTS, Legs, Task, World
from gatebot.env import as_world

#: Legs drawn from an environment's generator at a time, queued for its restarts.
LEG_BLOCK = 64


def _is_int(value) -> bool:
    return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))


def _num_envs(num_envs) -> int:
    if not _is_int(num_envs):
        raise ValueError(f"num_envs: {num_envs!r} is not an integer")
    if num_envs < 1:
        raise ValueError(f"num_envs: must be at least 1, found {num_envs}")
    return int(num_envs)


def _tasks(world, num_envs: int, config: str | None) -> list[Task]:
    """One task per environment; environments given the same world (the same name, text or
    ``World``) share its task."""
    worlds = list(world) if isinstance(world, (list, tuple)) else [world] * num_envs
    if len(worlds) != num_envs:
        raise ValueError(f"world: {len(worlds)} worlds given for {num_envs} environments")
    made: dict[Any, Task] = {}
    for w in worlds:
        key = w if isinstance(w, str) else id(w)
        if key not in made:
            made[key] = Task(as_world(w), config)
    return [made[w if isinstance(w, str) else id(w)] for w in worlds]


class NavigateVectorEnv(VectorEnv):
    """N copies of ``gatebot/Navigate-v0`` stepped together in Rust (see the module's
    documentation).

    ``world`` is one world or a list of ``num_envs``; ``observation`` and ``config`` are
    ``Navigate-v0``'s; ``seed`` seeds the environments as ``reset(seed=seed)`` would;
    ``threads`` is the threads a large batch is stepped on (one per core by default).
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        num_envs: int,
        world: str | World | list[str | World] = "concave",
        observation: str = "multibinary",
        config: str | None = None,
        seed: int | list[int | None] | None = None,
        threads: int | None = None,
        render_mode: str | None = None,
    ):
        num_envs = _num_envs(num_envs)
        if render_mode is not None:
            raise ValueError(f"render_mode: {render_mode!r}: the vector environment does not render")
        self.num_envs = num_envs
        self.tasks = _tasks(world, num_envs, config)
        self._legs = Legs(self.tasks, observation, threads)
        self.observation = observation
        self.max_steps = self._legs.max_steps()
        self.render_mode = None
        self.single_action_space = spaces.Discrete(len(MOTIONS))
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.single_observation_space = spaces.MultiBinary(8) if observation == "multibinary" else spaces.Discrete(256)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self._generators: list[np.random.Generator | None] = [None] * num_envs
        self._unfed = set(range(num_envs))
        self._seed(seed)

    def _seeds(self, seed) -> list[int | None]:
        """The seed of each environment: ``s + i`` for an int ``s``, a list's own, or none."""
        if seed is None:
            return [None] * self.num_envs
        if _is_int(seed):
            return [int(seed) + i for i in range(self.num_envs)]
        seeds = list(seed)
        if len(seeds) != self.num_envs:
            raise ValueError(f"seed: {len(seeds)} seeds given for {self.num_envs} environments")
        return seeds

    def _seed(self, seed) -> None:
        """Each environment given a seed gets a new generator and a new queue of legs."""
        for i, s in enumerate(self._seeds(seed)):
            if s is not None:
                self._generators[i], _ = seeding.np_random(int(s))
                self._feed(i, clear=True)

    def _feed(self, env: int, clear: bool = False) -> None:
        """Queues ``LEG_BLOCK`` legs from environment ``env``'s generator (a random one if it
        has none yet, as a ``gymnasium.Env`` makes one)."""
        generator = self._generators[env]
        if generator is None:
            generator = self._generators[env] = seeding.np_random()[0]
        self._legs.queue(env, generator.integers(RESTARTS, size=LEG_BLOCK), clear)
        self._unfed.discard(env)

    def _feed_all(self, envs) -> None:
        for env in envs:
            self._feed(env)

    def reset(self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None):
        """Restarts the environments (those of ``options["reset_mask"]``, or all): at leg
        ``options["leg"]`` (an int or N of them), else at the next leg drawn from each one's
        generator. Returns the observations and the info."""
        self._seed(seed)
        options = dict(options or {})
        mask = options.pop("reset_mask", None)
        if mask is not None:
            mask = np.asarray(mask)
            if mask.dtype != np.bool_ or mask.shape != (self.num_envs,) or not mask.any():
                raise ValueError(f"options.reset_mask: expected a bool array of shape ({self.num_envs},) with a True, found {mask.dtype} of shape {mask.shape}")
        legs = None
        if "leg" in options:
            legs = np.asarray(options["leg"])
            if legs.dtype.kind not in "iu" or legs.ndim > 1:
                raise ValueError(f"options.leg: {options['leg']!r} is neither a leg number nor an array of them")
            legs = np.broadcast_to(legs, (self.num_envs,)).astype(np.int64)
        self._feed_all(sorted(self._unfed))
        obs, info, hungry = self._legs.reset(mask, legs)
        self._feed_all(hungry)
        return obs, info

    def step(self, actions):
        """Steps each environment by its action (or restarts it, next-step autoreset):
        ``(observations, rewards, terminations, truncations, info)``, NumPy arrays of N."""
        actions = np.asarray(actions)
        if actions.dtype.kind not in "iu":
            raise ValueError(f"actions: dtype {actions.dtype} is not an integer dtype (motion codes 0-7)")
        if actions.shape != (self.num_envs,):
            raise ValueError(f"actions: shape {actions.shape}, expected ({self.num_envs},)")
        obs, rewards, terminated, truncated, info, hungry = self._legs.step(actions.astype(np.int64, copy=False))
        self._feed_all(hungry)
        return obs, rewards, terminated, truncated, info

    def render(self):
        """The vector environment does not render: ``None``."""
        return None
