"""gatebot's own GA (the paper's, in Rust) through `gatebot.evolve`: robot steps until the best
controller completes all 64 legs, and its legs in worlds it never saw.

    python gatebot_ga.py --world concave --seed 1
"""

import gatebot
from common import Clock, main


def learn(world="concave", seed=1, generations=500, threads=None):
    clock = Clock()
    best, history = gatebot.evolve(gatebot.World.builtin(world), seed=seed, generations=generations, threads=threads)
    legs = gatebot.Task(gatebot.World.builtin(world)).evaluate(best)["legs"]
    return {
        "learner": "gatebot GA (Rust)",
        "world": world,
        "seed": seed,
        "solved": legs == gatebot.RESTARTS,
        "robot_steps": history[-1]["robot_steps"],
        "check_steps": 0,
        "legs": legs,
        "seconds": clock.seconds(),
        "controller": best,
    }


if __name__ == "__main__":
    main(__doc__, learn, "generations", 500, "generations at most")
