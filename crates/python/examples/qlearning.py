"""Tabular Q-learning on the paper's 256 × 8 table (input states × motions), through the
Gymnasium environment `gatebot/Navigate-v0`.

The paper frames the task as "an associative delayed reinforcement problem" (§4); this is the
textbook learner for it. Legs are driven one after another from the 64 new positions in turn,
as the GA's episode drives them; every `--check-every` legs the greedy table (argmax of Q) is
evaluated on the whole task, and the run stops when it completes all 64 legs or the budget of
robot steps of experience runs out. The checks' own steps are counted apart.

    python qlearning.py --world concave --seed 1 --budget 2000000
"""

import numpy as np

import gatebot
from common import Clock, main


def learn(world="concave", seed=1, budget=2_000_000, alpha=0.2, gamma=0.99, epsilon=0.1, check_every=64):
    env = gatebot.NavigateEnv(world, observation="discrete")
    rng = np.random.default_rng(seed)
    q = np.zeros((256, 8))
    steps = legs = check_steps = 0
    clock = Clock()
    env.reset(seed=seed)
    solved, table, best = False, q.argmax(1).astype(np.uint8), -1
    while steps < budget and not solved:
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
            greedy = q.argmax(1).astype(np.uint8)
            result = env.task.evaluate_table(greedy)
            check_steps += result["steps"]
            if result["legs"] > best:
                best, table = result["legs"], greedy
            solved = result["legs"] == gatebot.RESTARTS
    return {
        "learner": "Q-learning (tabular, 256 × 8)",
        "world": world,
        "seed": seed,
        "solved": solved,
        "robot_steps": steps,
        "check_steps": check_steps,
        "legs": best,
        "seconds": clock.seconds(),
        "table": table,
    }


if __name__ == "__main__":
    main(__doc__, learn, "budget", 2_000_000, "robot steps of experience at most")
