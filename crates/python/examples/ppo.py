"""PPO from stable-baselines3 on `gatebot/Navigate-v0` (one leg an episode, legs drawn at
random), observation the 8 input bits. Every `--check-every` robot steps the deterministic
policy is read out as a motion table (its action for each of the 256 input states) and
evaluated on the whole task; the run stops when it completes all 64 legs or the budget runs
out.

    pip install stable-baselines3
    python ppo.py --world concave --seed 1 --budget 1000000
"""

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback

import gatebot
from common import Clock, main

STATES = np.array([[(x >> i) & 1 for i in range(8)] for x in range(256)], dtype=np.int8)


def policy_table(model):
    actions, _ = model.predict(STATES, deterministic=True)
    return np.asarray(actions, dtype=np.uint8)


class Check(BaseCallback):
    """Evaluates the policy's table every `every` steps; stops training once it solves the task."""

    def __init__(self, task, every):
        super().__init__()
        self.task, self.every = task, every
        self.best, self.table, self.solved, self.check_steps, self.steps_at = -1, None, False, 0, 0

    def _on_step(self):
        if self.num_timesteps % self.every:
            return True
        table = policy_table(self.model)
        result = self.task.evaluate_table(table)
        self.check_steps += result["steps"]
        if result["legs"] > self.best:
            self.best, self.table = result["legs"], table
        self.solved = result["legs"] == gatebot.RESTARTS
        self.steps_at = self.num_timesteps
        return not self.solved


def learn(world="concave", seed=1, budget=1_000_000, check_every=10_000):
    # a policy of two 64-unit layers: more threads than one only contend (and on a shared
    # machine slowed learning several-fold)
    torch.set_num_threads(1)
    env = gym.make("gatebot/Navigate-v0", world=world)
    task = env.unwrapped.task
    clock = Clock()
    model = PPO("MlpPolicy", env, seed=seed, verbose=0, device="cpu")
    check = Check(task, check_every)
    model.learn(total_timesteps=budget, callback=check)
    return {
        "learner": "PPO (stable-baselines3, MLP)",
        "world": world,
        "seed": seed,
        "solved": check.solved,
        "robot_steps": check.steps_at if check.solved else model.num_timesteps,
        "check_steps": check.check_steps,
        "legs": check.best,
        "seconds": clock.seconds(),
        "table": check.table if check.table is not None else policy_table(model),
    }


if __name__ == "__main__":
    main(__doc__, learn, "budget", 1_000_000, "robot steps of experience at most")
