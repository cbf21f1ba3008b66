"""Steps a second from Python: `gatebot.vector.NavigateVectorEnv` of N robots beside a
Gymnasium `SyncVectorEnv` of N `Navigate-v0` and beside the single `Navigate-v0`.

Each is driven with uniformly random motions drawn beforehand (64 batches, used in turn), in
`concave`, with its own autoreset (the vector environments' next-step one; the single
environment is reset by the loop at each end), for `--seconds` a run; the figure is the median
of `--repeats` runs, in robot steps (environment steps) a second. The vector environment steps
on `--threads` threads (one per core by default); `--no-sync` leaves out the slow ones.

    python bench_vector.py --sizes 1 16 256 4096 --seconds 1 --repeats 3
    python bench_vector.py --sizes 4096 --threads 1 --no-sync
"""

import argparse
import json
import statistics
import time

import gymnasium as gym
import numpy as np

import gatebot  # noqa: F401  (registers gatebot/Navigate-v0)
from gatebot.vector import NavigateVectorEnv

ENV_ID = "gatebot/Navigate-v0"


def timed(step, batch, seconds):
    """Robot steps a second of `step()` (which steps `batch` robots), run for `seconds`."""
    calls, start = 0, time.perf_counter()
    while True:
        for _ in range(8):
            step(calls)
            calls += 1
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return calls * batch / elapsed


def vector_rate(env, n, seconds):
    """A vector environment's robot steps a second."""
    env.reset(seed=1)
    actions = np.random.default_rng(0).integers(8, size=(64, n))
    return timed(lambda k: env.step(actions[k % 64]), n, seconds)


def single_rate(env, seconds):
    """The single environment's robot steps a second, reset by the loop at each end."""
    env.reset(seed=1)
    actions = np.random.default_rng(0).integers(8, size=4096).tolist()

    def step(k):
        _, _, terminated, truncated, _ = env.step(actions[k % 4096])
        if terminated or truncated:
            env.reset()

    return timed(step, 1, seconds)


def median_of(repeats, rate):
    return statistics.median(rate() for _ in range(repeats))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[1, 16, 256, 4096])
    parser.add_argument("--seconds", type=float, default=1.0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--threads", type=int, default=None)
    parser.add_argument("--no-sync", action="store_true", help="only NavigateVectorEnv")
    args = parser.parse_args()

    rows = {}
    if not args.no_sync:
        made = gym.make(ENV_ID, world="concave")
        rows["single (gym.make)"] = median_of(args.repeats, lambda: single_rate(made, args.seconds))
        rows["single (unwrapped)"] = median_of(args.repeats, lambda: single_rate(made.unwrapped, args.seconds))
    for n in args.sizes:
        native = NavigateVectorEnv(n, world="concave", threads=args.threads)
        rows[f"NavigateVectorEnv N={n}"] = median_of(args.repeats, lambda: vector_rate(native, n, args.seconds))
        if not args.no_sync:
            sync = gym.make_vec(ENV_ID, num_envs=n, vectorization_mode="sync", world="concave")
            rows[f"SyncVectorEnv N={n}"] = median_of(args.repeats, lambda: vector_rate(sync, n, args.seconds))
    for name, rate in rows.items():
        print(json.dumps({"env": name, "steps_per_second": round(rate)}))


if __name__ == "__main__":
    main()
