"""What calling gatebot from Python costs: `Task.evaluate_batch` beside the Rust CLI doing the
same work, per robot step, on the same threads.

The work is N evaluations of one controller in one world, each the episode and the 64 legs as
`gatebot run` reports them: in Python one `evaluate_batch` of N identical rows, in the CLI one
`gatebot assess --worlds W,W,…` of N copies of the world. The robot steps are the same, but
the CLI also starts a process and builds the task N times (each world validated, its 64 new
positions drawn), so its side is an upper bound of the CLI's cost. Both evaluate in parallel
on `--threads` threads (the CLI: one per core, so run it on a machine of that many cores).

    python bench_batch.py --gatebot target/release/gatebot --n 256 --repeats 5
"""

import argparse
import json
import os
import statistics
import subprocess
import time
from pathlib import Path

import numpy as np

import gatebot

ROOT = Path(__file__).resolve().parents[3]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--gatebot", default=os.environ.get("GATEBOT_BIN", str(ROOT / "target/release/gatebot")))
    parser.add_argument("--controller", default=str(ROOT / "controllers/evolved/concave-seed1.json"))
    parser.add_argument("--world", default="concave")
    parser.add_argument("--n", type=int, default=256)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--threads", type=int, default=os.cpu_count())
    args = parser.parse_args()

    controller = gatebot.Controller.from_file(args.controller)
    task = gatebot.Task(gatebot.World.builtin(args.world))
    bits = np.tile(controller.to_numpy(), (args.n, 1))
    worlds = ",".join([args.world] * args.n)
    python, cli = [], []
    for _ in range(args.repeats):
        start = time.perf_counter()
        batch = task.evaluate_batch(bits, threads=args.threads)
        python.append(time.perf_counter() - start)
        start = time.perf_counter()
        done = subprocess.run(
            [args.gatebot, "assess", "--controller", args.controller, "--worlds", worlds, "--json"],
            capture_output=True, text=True, check=True,
        )
        cli.append(time.perf_counter() - start)
    rows = json.loads(done.stdout)["worlds"]
    assert [r["legs"] for r in rows] == batch["legs"].tolist(), "the same work gives the same legs"
    py_s, cli_s = statistics.median(python), statistics.median(cli)
    print(json.dumps({
        "world": args.world,
        "evaluations": args.n,
        "threads": args.threads,
        "python_seconds": py_s,
        "cli_seconds": cli_s,
        "python_over_cli": py_s / cli_s - 1.0,
    }))


if __name__ == "__main__":
    main()
