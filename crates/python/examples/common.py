"""What the learner scripts share: the unseen worlds a learned controller is judged in, and
how a result is reported.

The unseen worlds are the eight hand-made held-out worlds shipped with gatebot (other arena
sizes and shapes, made by hand) and worlds the generator makes from seeds of the held-out range
(2^40 on), which training never draws. None of the learners here ever sees them.
"""

import argparse
import json
import time

import numpy as np

import gatebot

HELD_OUT_SEED = 1 << 40
HAND_MADE = ["small3", "open4x5", "wall5", "tees6x4", "clutter6x5", "zigzag3.5x6", "pockets7x5", "wide8x6"]


def unseen_tasks(generated=8):
    """The tasks of the hand-made held-out worlds and of `generated` held-out generated ones."""
    worlds = [gatebot.World.builtin(name) for name in HAND_MADE]
    worlds += [gatebot.generate_world(HELD_OUT_SEED + k) for k in range(generated)]
    return [gatebot.Task(w) for w in worlds]


def unseen_legs(evaluate, tasks):
    """The share of the legs a controller completes in `tasks`: `evaluate(task)` gives its
    `Task.evaluate` (or `evaluate_table`) result there."""
    legs = [evaluate(task)["legs"] for task in tasks]
    return sum(legs) / (64 * len(legs))


class Clock:
    """Wall time since it was made."""

    def __init__(self):
        self.start = time.perf_counter()

    def seconds(self):
        return time.perf_counter() - self.start


def report(result):
    """Prints one learner's result as a JSON line."""
    print(json.dumps(result, ensure_ascii=False), flush=True)


def judged(result, tasks):
    """`result` with the share of the legs its learned controller completes in `tasks`
    (`unseen_legs`); the controller (a `Controller`, or a motion `table`) is dropped."""
    if "controller" in result:
        best = result.pop("controller")
        result["unseen_legs"] = unseen_legs(lambda task: task.evaluate(best), tasks)
    else:
        table = result.pop("table")
        result["unseen_legs"] = unseen_legs(lambda task: task.evaluate_table(table), tasks)
    return result


def main(doc, learn, limit, default, what, **options):
    """A learner script's command line: `--world`, `--seed` and its limit (`--budget` or
    `--generations`, passed to `learn` under that name), and the integer `options` given as
    `name=(default, help)`, passed to `learn` by name too; prints the judged result."""
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("--world", default="concave")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument(f"--{limit}", type=int, default=default, help=what)
    for name, (value, help) in options.items():
        parser.add_argument(f"--{name}", type=int, default=value, help=help)
    args = parser.parse_args()
    result = learn(args.world, args.seed, **{name: getattr(args, name) for name in [limit, *options]})
    report(judged(result, unseen_tasks()))


def median(values):
    return float(np.median(values)) if values else float("nan")
