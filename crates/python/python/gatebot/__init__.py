"""gatebot from Python: gate-level evolvable hardware for robot navigation.

The robot of Keymeulen et al., *Robot Learning using Gate-Level Evolvable Hardware* (1998):
worlds, controllers (evolvable PLAs of 950 fuse bits), the paper's task and its evaluation,
the GA, and a Gymnasium environment. Every number is the one the ``gatebot`` CLI prints,
computed by the same Rust code.

>>> import gatebot
>>> task = gatebot.Task(gatebot.World.builtin("convex"))
>>> task.evaluate(gatebot.Controller.handcoded())["legs"]
64

Importing the package registers the Gymnasium environment ``gatebot/Navigate-v0``, whose
vector environment (``gymnasium.make_vec``) is ``gatebot.vector.NavigateVectorEnv``.
"""

from gatebot._gatebot import (
    ARCHITECTURE_BITS,
    MOTIONS,
    RESTARTS,
    Controller,
    Leg,
    Legs,
    Task,
    World,
    __version__,
    builtin_worlds,
    evolve,
    generate_world,
)
from gatebot.env import NavigateEnv, register_envs
from gatebot.vector import NavigateVectorEnv

__all__ = [
    "ARCHITECTURE_BITS",
    "MOTIONS",
    "RESTARTS",
    "Controller",
    "Leg",
    "Legs",
    "NavigateEnv",
    "NavigateVectorEnv",
    "Task",
    "World",
    "__version__",
    "builtin_worlds",
    "evolve",
    "generate_world",
]

register_envs()
