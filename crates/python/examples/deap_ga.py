"""The paper's GA written with DEAP, scoring each individual with `Task.assess` one call at a
time: the same population (20), tournament (5), elitism, row-wise uniform crossover (0.5) and
the five mutation kinds read per row and array (rate 0.1, AND remove weighted 0.5), the same
initialisation (AND fuse direct 0.3, inverse 0.3; OR fuse 0.5) and the same score (the paper's
fitness plus the legs completed, leg credit) as gatebot's own GA — but its own random streams,
so not the same bits. What it shows beside `gatebot_ga.py` is what the Rust evolution loop buys.

    pip install deap
    python deap_ga.py --world concave --seed 1
"""

import random

import numpy as np
from deap import base, creator, tools

import gatebot
from common import Clock, main

ROWS, INPUTS, OUTPUTS = 50, 8, 3
WIDTH = 2 * INPUTS + OUTPUTS  # 19 bits a row: direct/inverse fuse per input, then the OR fuses
POPULATION, TOURNAMENT, CROSSOVER, MUTATION = 20, 5, 0.5, 0.1
AND_KINDS, AND_WEIGHTS = ("remove", "direct", "inverse"), (0.5, 1.0, 1.0)


def init_individual(rng):
    bits = [False] * (ROWS * WIDTH)
    for r in range(ROWS):
        for i in range(INPUTS):
            u = rng.random()
            if u < 0.3:
                bits[r * WIDTH + 2 * i] = True
            elif u < 0.6:
                bits[r * WIDTH + 2 * i + 1] = True
        for j in range(OUTPUTS):
            bits[r * WIDTH + 2 * INPUTS + j] = rng.random() < 0.5
    return creator.Individual(bits)


def crossover_rows(a, b, rng):
    child = creator.Individual(a)
    for r in range(ROWS):
        if rng.random() < 0.5:
            child[r * WIDTH:(r + 1) * WIDTH] = b[r * WIDTH:(r + 1) * WIDTH]
    return child


def mutate(ind, rng):
    for r in range(ROWS):
        base_ = r * WIDTH
        if rng.random() < MUTATION:
            kind = rng.choices(AND_KINDS, AND_WEIGHTS)[0]
            i = rng.randrange(INPUTS)
            ind[base_ + 2 * i] = kind == "direct"
            ind[base_ + 2 * i + 1] = kind == "inverse"
        if rng.random() < MUTATION:
            ind[base_ + 2 * INPUTS + rng.randrange(OUTPUTS)] = rng.random() < 0.5
    return ind


def learn(world="concave", seed=1, generations=500):
    rng = random.Random(seed)
    random.seed(seed)  # DEAP's selection draws from the random module
    task = gatebot.Task(gatebot.World.builtin(world))
    if not hasattr(creator, "Individual"):
        creator.create("Score", base.Fitness, weights=(1.0,))
        creator.create("Individual", list, fitness=creator.Score)
    clock = Clock()
    steps = 0

    def evaluate(ind):
        nonlocal steps
        a = task.assess(gatebot.Controller.from_bits(np.array(ind, dtype=bool)))
        steps += a["steps"]
        ind.legs = a["legs"]
        return (a["fitness"] + a["legs"],)

    population = [init_individual(rng) for _ in range(POPULATION)]
    for ind in population:
        ind.fitness.values = evaluate(ind)
    for generation in range(generations):
        elite = tools.selBest(population, 1)[0]
        if elite.legs == gatebot.RESTARTS:
            break
        offspring = [elite]
        while len(offspring) < POPULATION:
            (a,) = tools.selTournament(population, 1, TOURNAMENT)
            if rng.random() < CROSSOVER:
                (b,) = tools.selTournament(population, 1, TOURNAMENT)
                child = crossover_rows(a, b, rng)
            else:
                child = creator.Individual(a)
            child = mutate(child, rng)
            child.fitness.values = evaluate(child)
            offspring.append(child)
        population = offspring
    best = tools.selBest(population, 1)[0]
    return {
        "learner": "GA in DEAP (Task.assess per individual)",
        "world": world,
        "seed": seed,
        "solved": best.legs == gatebot.RESTARTS,
        "robot_steps": steps,
        "check_steps": 0,
        "legs": best.legs,
        "seconds": clock.seconds(),
        "controller": gatebot.Controller.from_bits(np.array(best, dtype=bool)),
    }


if __name__ == "__main__":
    main(__doc__, learn, "generations", 500, "generations at most")
