"""What calling gatebot from Python costs: `Task.evaluate_batch` beside the same batch in Rust.

The batch is 256 rows of 950 architecture bits (the hand-coded controller's rows, then empty
rows, which drive nothing), each made a controller and assessed in `concave`: its episode and
its 64 legs, the numbers `gatebot run` reports. `gatebot bench --json` times that batch in
Rust (`batch_seconds`: the same core function, on one thread per core, the median of 5); here
`evaluate_batch` runs it from a numpy array on as many threads, also the median of 5. The two
alternate `--repeats` times, so that both see the machine in the same state, and the medians
are compared. The robot steps are the same on both sides, so the ratio of the times is the
ratio per robot step.

    python bench_batch.py --gatebot target/release/gatebot --repeats 3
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
BATCH = 256


def batch_bits():
    """The batch's rows: the hand-coded controller's bits, padded with empty rows to 950."""
    handcoded = gatebot.Controller.handcoded()
    row = np.zeros(gatebot.ARCHITECTURE_BITS, dtype=bool)
    row[: len(handcoded.to_numpy())] = handcoded.to_numpy()
    padded = gatebot.Controller.from_bits(row)
    assert np.array_equal(padded.motion_table(), handcoded.motion_table()), "empty rows drive nothing"
    return np.tile(row, (BATCH, 1))


def python_seconds(task, bits, threads):
    """The median of 5 `evaluate_batch` calls, in seconds."""
    times = []
    for _ in range(5):
        start = time.perf_counter()
        task.evaluate_batch(bits, threads=threads)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--gatebot", default=os.environ.get("GATEBOT_BIN", str(ROOT / "target/release/gatebot")))
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()

    threads = os.cpu_count()
    task = gatebot.Task(gatebot.World.builtin("concave"))
    bits = batch_bits()
    python, rust = [], []
    for _ in range(args.repeats):
        python.append(python_seconds(task, bits, threads))
        done = subprocess.run(
            [args.gatebot, "bench", "--json", "--generations", "1"],
            capture_output=True, text=True, check=True,
        )
        bench = json.loads(done.stdout)
        assert bench["batch_assessments"] == BATCH and bench["threads"] == threads
        rust.append(bench["batch_seconds"])
    py_s, rust_s = statistics.median(python), statistics.median(rust)
    print(json.dumps({
        "world": "concave",
        "assessments": BATCH,
        "threads": threads,
        "python_seconds": python,
        "rust_seconds": rust,
        "python_over_rust": py_s / rust_s - 1.0,
    }))


if __name__ == "__main__":
    main()
