"""gatebot from Python in a minute: a world, the hand-coded controller's evaluation, an
evolution, a batch of random controllers, and a leg of the Gymnasium environment.

    pip install ./crates/python
    python crates/python/examples/quickstart.py
"""

import gymnasium as gym
import numpy as np

import gatebot

world = gatebot.World.builtin("concave")
task = gatebot.Task(world)
print(world)

# the numbers `gatebot run --json --controller handcoded --world concave` prints
print("hand-coded:", task.evaluate(gatebot.Controller.handcoded()))

# the paper's GA, as `gatebot evolve --world concave --seed 1` runs it
best, history = gatebot.evolve(world, seed=1)
print(f"evolved: {len(history)} generations, {history[-1]['robot_steps']:,} robot steps;",
      task.evaluate(best)["legs"], "of 64 legs")

# 100 random controllers at once, on every core
bits = np.random.default_rng(1).random((100, gatebot.ARCHITECTURE_BITS)) < 0.3
batch = task.evaluate_batch(bits)
print("random controllers: best", batch["legs"].max(), "legs, mean", batch["legs"].mean())

# one leg of gatebot/Navigate-v0, driven by the evolved controller's motion table
env = gym.make("gatebot/Navigate-v0", world="concave", observation="discrete")
state, info = env.reset(seed=1)
total, done = 0.0, False
while not done:
    state, reward, terminated, truncated, info = env.step(best.motion(state))
    total += reward
    done = terminated or truncated
print(f"leg {info['leg']}: {'reached' if info['reached'] else 'not reached'} in {info['steps']} motions, return {total:.3f}")
