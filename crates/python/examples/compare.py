"""The learner table: gatebot's GA, the same GA in DEAP, tabular Q-learning and PPO on the
paper's task, seed by seed — robot steps of experience until a controller completes all 64
legs of the world (median and quartiles over the seeds, a run that never does counted at its
budget, shown as "> budget"), wall time, and the share of the legs that controller completes
in worlds it never saw (`common.unseen_tasks`). Writes Markdown and JSON.

    python compare.py --seeds 5 --learners ga,deap,q,ppo --out ../../../docs/learners
"""

import argparse
import importlib
import json
from pathlib import Path

import numpy as np

from common import judged, unseen_tasks

# each learner's script and how it is called: (world, seed, budget) -> result; imported only
# when asked for, so that a learner's optional dependency (deap, stable-baselines3) is needed
# only for it
LEARNERS = {
    "ga": ("gatebot_ga", lambda m, world, seed, budget: m.learn(world, seed)),
    "deap": ("deap_ga", lambda m, world, seed, budget: m.learn(world, seed)),
    "q": ("qlearning", lambda m, world, seed, budget: m.learn(world, seed, budget=budget)),
    "ppo": ("ppo", lambda m, world, seed, budget: m.learn(world, seed, budget=budget)),
}


def summary(results, budget):
    steps = [r["robot_steps"] if r["solved"] else budget for r in results]
    q1, med, q3 = np.percentile(steps, [25, 50, 75])
    solved = sum(r["solved"] for r in results)
    return {
        "learner": results[0]["learner"],
        "seeds": len(results),
        "solved": solved,
        "median_steps": med,
        "q1_steps": q1,
        "q3_steps": q3,
        "median_unsolved": solved * 2 <= len(results),
        "median_seconds": float(np.median([r["seconds"] for r in results])),
        "mean_legs": float(np.mean([r["legs"] for r in results])),
        "unseen_legs": float(np.mean([r["unseen_legs"] for r in results])),
    }


def markdown(world, rows, budgets):
    lines = [
        f"| learner ({world}) | solved | robot steps to 64 legs: median (quartiles) | wall time (median) | legs at the end (mean) | unseen worlds' legs |",
        "|---|---|---|---|---|---|",
    ]
    for key, row in rows.items():
        cap = budgets[key]
        med = f"> {cap:,.0f}" if row["median_unsolved"] else f"{row['median_steps']:,.0f}"
        lines.append(
            f"| {row['learner']} | {row['solved']}/{row['seeds']} | {med} ({row['q1_steps']:,.0f}–{row['q3_steps']:,.0f}) "
            f"| {row['median_seconds']:.1f} s | {row['mean_legs']:.1f} | {100 * row['unseen_legs']:.1f}% |"
        )
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--world", default="concave")
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--learners", default=",".join(LEARNERS))
    parser.add_argument("--q-budget", type=int, default=2_000_000)
    parser.add_argument("--ppo-budget", type=int, default=1_000_000)
    parser.add_argument("--out", type=Path, help="write OUT.md and OUT.json")
    args = parser.parse_args()
    tasks = unseen_tasks()
    budgets = {"ga": 0, "deap": 0, "q": args.q_budget, "ppo": args.ppo_budget}
    rows, runs = {}, {}
    for key in args.learners.split(","):
        if key not in LEARNERS:
            raise SystemExit(f"--learners: {key!r} is not one of {', '.join(LEARNERS)}")
        script, learn = LEARNERS[key]
        module = importlib.import_module(script)
        results = []
        for seed in range(1, args.seeds + 1):
            result = judged(learn(module, args.world, seed, budgets[key]), tasks)
            print(json.dumps(result, ensure_ascii=False), flush=True)
            results.append(result)
        if key in ("ga", "deap"):
            # the GAs run to a generation cap: an unsolved run is counted at its own steps
            budgets[key] = max(r["robot_steps"] for r in results)
        rows[key], runs[key] = summary(results, budgets[key]), results
    text = markdown(args.world, rows, budgets)
    print(text)
    if args.out:
        args.out.with_suffix(".md").write_text(text)
        args.out.with_suffix(".json").write_text(json.dumps({"world": args.world, "summary": rows, "runs": runs}, indent=2) + "\n")


if __name__ == "__main__":
    main()
