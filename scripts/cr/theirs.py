#!/usr/bin/env python3
"""Runs the UPOM authors' own RAE and UPOM on their chargeable-robot problems, for the
figures `cargo run --release -p lab -- upom --authors` is compared with.

In a checkout of `patras91/rae_release` (commit 0e5faff) with the three fixes it needs on
Python 3 (the GUI import in `shared/gui.py`, `isAlive` for `is_alive` in `actors/RAE/RAE.py`;
the `successratio`/`successRatio` mismatch matters only for `--utility successRatio`), and
numpy, this runs `main.py --domain fetch --problem problemN --planner UPOM --n_RO R --depth 50`
(their defaults otherwise: utility efficiency, heuristic h2) `--runs` times per problem and
averages their per-task summary lines (`PrintResultSummaryVersion2`: `v2 succ total retries
... eff ...`, one per task or emergency) the way `rae_host::upom` averages ours: success and
retries per task, efficiency per task (0 for a failed one). Their code takes no seed, so
each run is a fresh draw.

Usage: scripts/cr/theirs.py RAE_RELEASE_DIR [--problems 3,35,50,100,110,120] [--n_RO 100]
    [--runs 50] [--planner UPOM|None] [--python python3]
"""

import argparse
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--problems", default="3,35,50,100,110,120")
    ap.add_argument("--n_RO", type=int, default=100)
    ap.add_argument("--runs", type=int, default=50)
    ap.add_argument("--planner", default="UPOM")
    ap.add_argument("--python", default=sys.executable)
    args = ap.parse_args()
    print(f"their {args.planner}, {args.n_RO} rollouts, depth 50, {args.runs} runs each")
    print(f"{'problem':<8} {'success':>8} {'retry':>8} {'efficiency':>10} {'tasks':>6}")
    for p in args.problems.split(","):
        succ = retries = tasks = 0
        eff = 0.0
        for _ in range(args.runs):
            out = subprocess.run(
                [args.python, "main.py", "--domain", "fetch", "--problem", f"problem{p}",
                 "--planner", args.planner, "--n_RO", str(args.n_RO), "--depth", "50"],
                cwd=args.dir, capture_output=True, text=True, timeout=600,
            ).stdout
            for line in out.splitlines():
                f = line.split()
                if len(f) >= 7 and f[0] == "v2":
                    succ += int(f[1])
                    tasks += int(f[2])
                    retries += int(f[3])
                    eff += float(f[6])
        n = max(tasks, 1)
        print(f"{p:<8} {succ / n:>8.3f} {retries / n:>8.3f} {eff / n:>10.4f} {tasks:>6}",
              flush=True)


if __name__ == "__main__":
    main()
