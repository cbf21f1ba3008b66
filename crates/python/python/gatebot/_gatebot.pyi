"""Type stubs of gatebot's extension module (Rust, PyO3)."""

from typing import Any, Optional, Union

import numpy as np
import numpy.typing as npt

__version__: str
#: Legs of the task: the start and the 63 further new positions.
RESTARTS: int
#: Architecture bits of a robot-sized PLA of the paper's 50 rows.
ARCHITECTURE_BITS: int
#: The paper's eight motions' names, by code (SPEC §2).
MOTIONS: tuple[str, ...]

class World:
    """A world: an arena, its obstacles, the start and the target (SPEC §4's TOML format)."""

    @staticmethod
    def builtin(name: str) -> "World":
        """The built-in world ``name``; ``ValueError`` naming the built-in worlds if none."""
    @staticmethod
    def from_toml(path_or_text: str) -> "World":
        """A world from TOML text, or from the file it names; ``ValueError`` naming the file and field."""
    @property
    def name(self) -> str: ...
    @property
    def width(self) -> float: ...
    @property
    def height(self) -> float: ...
    @property
    def start(self) -> tuple[float, float, float]:
        """``(x, y, heading)``, metres and radians."""
    @property
    def target(self) -> tuple[float, float]: ...
    def to_toml(self) -> str: ...

def generate_world(seed: int, recipe: Optional[str] = None) -> World:
    """The generator's world of ``seed`` (``gen-SEED``), from a recipe (TOML text or file)."""

def builtin_worlds() -> list[str]:
    """Every built-in world's name."""

class Controller:
    """A robot-sized evolvable PLA (8 inputs, 3 outputs) and its motion table."""

    @staticmethod
    def from_file(path: str) -> "Controller":
        """A ``gatebot-controller`` JSON file (as ``best.json``), or ``"handcoded"``."""
    @staticmethod
    def from_bits(bits: Union[str, npt.NDArray[np.bool_], npt.NDArray[np.uint8]]) -> "Controller":
        """A 50-row controller from its 950 architecture bits, bit 0 first (SPEC §3)."""
    @staticmethod
    def handcoded() -> "Controller":
        """The hand-coded controller of the paper's Fig. 11."""
    @property
    def name(self) -> str: ...
    def motion_table(self) -> npt.NDArray[np.uint8]:
        """The motion code (0-7) of each of the 256 input states."""
    def motion(self, x: int) -> int: ...
    def bits(self) -> str: ...
    def to_numpy(self) -> npt.NDArray[np.bool_]: ...
    def to_json(self) -> str: ...

class Task:
    """The paper's task in one world: the episode over the 64 new positions, and each leg."""

    def __init__(self, world: World, config: Optional[str] = None) -> None: ...
    @property
    def world(self) -> str: ...
    @property
    def max_steps(self) -> int: ...
    def evaluate(self, controller: Controller) -> dict[str, Any]:
        """The fields and numbers of ``gatebot run --json``."""
    def assess(self, controller: Controller) -> dict[str, Any]:
        """Scored as the GA scores it: fitness, reaches, legs, hits, steps (of all 64 legs)."""
    def evaluate_table(self, table: npt.NDArray[np.uint8]) -> dict[str, Any]:
        """A learner's motion table (256 codes, 0-7) evaluated as ``evaluate`` does."""
    def evaluate_batch(
        self, bits: npt.NDArray[np.bool_], threads: Optional[int] = None
    ) -> dict[str, Any]:
        """An (N, 950) bool array evaluated in parallel; a dict of arrays of length N."""

class Leg:
    """One leg driven a motion at a time: 0 from the start, k from the k-th new position."""

    def __init__(self, task: Task, leg: int) -> None: ...
    def observe(self) -> int:
        """The input state sensed where the robot is (0-255)."""
    def step(self, motion: int) -> tuple[int, bool, bool]:
        """Moves by ``motion`` (0-7): ``(inputs after, reached, hit)``."""
    @property
    def steps(self) -> int: ...
    @property
    def end(self) -> Optional[str]: ...
    @property
    def pose(self) -> tuple[float, float, float]: ...
    @property
    def distance(self) -> float: ...
    @property
    def env_dim(self) -> float: ...
    def render(self, scale: float = 1.0) -> npt.NDArray[np.uint8]:
        """The world and the path so far as an (H, W, 3) uint8 image."""

class Legs:
    """N legs in progress stepped together (the engine of ``gatebot.vector.NavigateVectorEnv``)."""

    def __init__(self, tasks: list[Task], observation: str = "multibinary", threads: Optional[int] = None) -> None: ...
    def __len__(self) -> int: ...
    def max_steps(self) -> npt.NDArray[np.int64]: ...
    def queue(self, env: int, legs: npt.NDArray[np.int64], clear: bool = False) -> None:
        """Appends legs (0-63) to environment ``env``'s queue of restarts."""
    def reset(
        self, mask: Optional[npt.NDArray[np.bool_]] = None, legs: Optional[npt.NDArray[np.int64]] = None
    ) -> tuple[npt.NDArray[Any], dict[str, Any], list[int]]:
        """Restarts the robots of ``mask`` (all without it): ``(observations, info, hungry)``."""
    def step(
        self, actions: npt.NDArray[np.int64]
    ) -> tuple[
        npt.NDArray[Any], npt.NDArray[np.float64], npt.NDArray[np.bool_], npt.NDArray[np.bool_], dict[str, Any], list[int]
    ]:
        """One step of every robot (next-step autoreset): ``(obs, rewards, terminated, truncated, info, hungry)``."""

def evolve(
    world: World,
    seed: int = 1,
    generations: Optional[int] = None,
    config: Optional[str] = None,
    threads: Optional[int] = None,
) -> tuple[Controller, list[dict[str, Any]]]:
    """``gatebot evolve`` in one world: the best controller and a dict per generation."""
