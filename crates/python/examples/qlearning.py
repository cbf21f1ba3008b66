"""Tabular Q-learning on the paper's 256 × 8 table (input states × motions), through the
Gymnasium environment `gatebot/Navigate-v0`.

The paper frames the task as "an associative delayed reinforcement problem" (§4); this is the
textbook learner for it. Legs are driven one after another from the 64 new positions in turn,
as the GA's episode drives them; every `--check-every` legs the greedy table (argmax of Q) is
evaluated on the whole task, and the run stops when it completes all 64 legs or the budget of
robot steps of experience runs out. The checks' own steps are counted apart.

With `--envs N` (N > 1) the same learner runs on the vector environment
`gatebot.vector.NavigateVectorEnv` of N robots: each step takes N transitions at once, and each
(state, motion) pair of the batch moves by `alpha` times the mean of its temporal-difference
errors in the batch (so a pair met many times in one batch takes one step, not many); legs are
drawn by the environment's seeded generators rather than in turn.

    python qlearning.py --world concave --seed 1 --budget 2000000
    python qlearning.py --world concave --seed 1 --budget 2000000 --envs 256
"""

import numpy as np

import gatebot
from common import Clock, main
from gatebot.vector import NavigateVectorEnv


class Best:
    """The best greedy table checked so far, and the steps the checks took."""

    def __init__(self, q):
        self.table, self.legs, self.check_steps, self.solved = q.argmax(1).astype(np.uint8), -1, 0, False

    def check(self, task, q):
        """Drives the greedy table of `q` in `task` on its own legs; keeps it if it is better."""
        greedy = q.argmax(1).astype(np.uint8)
        result = task.evaluate_table(greedy)
        self.check_steps += result["steps"]
        if result["legs"] > self.legs:
            self.legs, self.table = result["legs"], greedy
        self.solved = result["legs"] == gatebot.RESTARTS


def summary(learner, world, seed, steps, best, clock):
    """What a run of the learner reports."""
    return {
        "learner": learner,
        "world": world,
        "seed": seed,
        "solved": best.solved,
        "robot_steps": steps,
        "check_steps": best.check_steps,
        "legs": best.legs,
        "seconds": clock.seconds(),
        "table": best.table,
    }


def learn(world="concave", seed=1, budget=2_000_000, alpha=0.2, gamma=0.99, epsilon=0.1, check_every=64, envs=1):
    if envs > 1:
        return learn_vector(world, seed, budget, alpha, gamma, epsilon, check_every, envs)
    env = gatebot.NavigateEnv(world, observation="discrete")
    rng = np.random.default_rng(seed)
    q = np.zeros((256, 8))
    steps = legs = 0
    clock = Clock()
    env.reset(seed=seed)
    best = Best(q)
    while steps < budget and not best.solved:
        state, _ = env.reset(options={"leg": legs % gatebot.RESTARTS})
        done = False
        while not done and steps < budget:
            if rng.random() < epsilon:
                action = int(rng.integers(8))
            else:
                row = q[state]
                action = int(rng.choice(np.flatnonzero(row == row.max())))
            after, reward, terminated, truncated, _ = env.step(action)
            target = reward if terminated else reward + gamma * q[after].max()
            q[state, action] += alpha * (target - q[state, action])
            state, steps, done = after, steps + 1, terminated or truncated
        legs += 1
        if legs % check_every == 0 or steps >= budget:
            best.check(env.task, q)
    return summary("Q-learning (tabular, 256 × 8)", world, seed, steps, best, clock)


def learn_vector(world, seed, budget, alpha, gamma, epsilon, check_every, envs):
    """`learn` on `envs` robots at once (see the module's documentation)."""
    env = NavigateVectorEnv(envs, world, observation="discrete", seed=seed)
    task = env.tasks[0]
    rng = np.random.default_rng(seed)
    q = np.zeros((256, 8))
    steps = legs = 0
    clock = Clock()
    state, _ = env.reset()
    restarting = np.zeros(envs, dtype=bool)
    best, next_check = Best(q), check_every
    while steps < budget and not best.solved:
        row = q[state]
        ties = (row == row.max(axis=1, keepdims=True)) * (1.0 + rng.random(row.shape))
        explore = rng.random(envs) < epsilon
        action = np.where(explore, rng.integers(8, size=envs), ties.argmax(axis=1))
        after, reward, terminated, truncated, _ = env.step(action)
        # the autoreset's restarts took no motion: no transition to learn from
        moved = ~restarting
        s, a = state[moved], action[moved]
        target = reward[moved] + gamma * q[after[moved]].max(axis=1) * ~terminated[moved]
        pair = s * 8 + a
        errors = np.bincount(pair, weights=target - q[s, a], minlength=256 * 8)
        counts = np.bincount(pair, minlength=256 * 8)
        met = counts > 0
        q.reshape(-1)[met] += alpha * errors[met] / counts[met]
        steps += int(moved.sum())
        restarting = terminated | truncated
        legs += int(restarting.sum())
        state = after
        if legs >= next_check or steps >= budget:
            next_check = legs + check_every
            best.check(task, q)
    return summary(f"Q-learning (tabular, 256 × 8) on {envs} robots at once", world, seed, steps, best, clock)


if __name__ == "__main__":
    main(__doc__, learn, "budget", 2_000_000, "robot steps of experience at most", envs=(1, "robots at once (the vector environment when more than 1)"))
