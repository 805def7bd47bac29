#!/usr/bin/env python3
"""Times GTPyhop on the blocks bench's problems, for the ratio against our SeRPE.

The problems are `domains::blocks::{b10,b100,b400}::problem(seed)`, made again here from the
same seed by the same generator (xorshift64*, random towers; `domains/src/blocks.rs`), with the
blocks named `b0`, `b1`, ... in the order of our `Block` type, so that GTPyhop's
`all_clear_blocks` meets them in our `exists` order. The planner is GTPyhop's own blocks_htn
example (`m_moveblocks` with `status` and `is_done`, the domain as its package ships it), asked
for `[('achieve', goal)]` with a multigoal of every block's goal position.

With `--work` it prints instead what GTPyhop's algorithm (ours too: the plans are the same)
looks at per node on each problem: the blocks its two scans visit and the rounds of `is_done`,
counted by running the algorithm here, without GTPyhop.

For each size it prints the median time of one `find_plan` over `--runs` runs, the plan's
length (ours is printed by `cargo bench -p rae-tests --bench blocks`, "plan of N commands";
`tests/tests/serpe_blocks.rs` checks that our plans are these, command for command), and a
short digest of the plan.

Usage (GTPyhop from PyPI in a virtual environment):

    python3 -m venv /tmp/gtp && /tmp/gtp/bin/pip install gtpyhop==2.0.2
    /tmp/gtp/bin/python scripts/blocks/gtpyhop_bench.py [--sizes 10,100,400] [--seed 1]
        [--runs 21] [--strategy recursive_dfs|iterative_dfs_backtracking|iterative_greedy]
    python3 scripts/blocks/gtpyhop_bench.py --work [--sizes 10,100,400]
"""

import argparse
import contextlib
import hashlib
import io
import statistics
import sys
import time

MASK = (1 << 64) - 1
TABLE = None


class Xorshift:
    """`domains::blocks::Xorshift`: xorshift64*."""

    def __init__(self, seed):
        self.x = seed if seed != 0 else 0x9E3779B97F4A7C15

    def next_u64(self):
        x = self.x
        x ^= x >> 12
        x ^= (x << 25) & MASK
        x ^= x >> 27
        self.x = x
        return (x * 0x2545F4914F6CDD1D) & MASK

    def below(self, n):
        return self.next_u64() % n


def towers(n, rng):
    """`domains::blocks::towers`: what each block sits on (an index, or TABLE)."""
    order = list(range(n))
    for i in range(n - 1, 0, -1):
        j = rng.below(i + 1)
        order[i], order[j] = order[j], order[i]
    on = [TABLE] * n
    for k in range(1, n):
        if rng.below(10) < 7:
            on[order[k]] = order[k - 1]
    return on


def problem(n, seed):
    """The start (pos, clear) and goal positions of `problem(seed)` for `n` blocks."""
    rng = Xorshift(seed)
    start = towers(n, rng)
    goal = towers(n, rng)
    name = lambda i: "table" if i is TABLE else f"b{i}"
    pos = {f"b{i}": name(start[i]) for i in range(n)}
    below = set(i for i in start if i is not TABLE)
    clear = {f"b{i}": i not in below for i in range(n)}
    goal_pos = {f"b{i}": name(goal[i]) for i in range(n)}
    return pos, clear, goal_pos


def work(n, seed):
    """Runs `m_moveblocks` on problem `seed` of `n` blocks, counting what its scans do."""
    pos, clear, goal = problem(n, seed)
    looked = rounds = moves = 0

    def done(b):
        nonlocal rounds
        while True:
            rounds += 1
            if pos[b] != goal[b]:
                return False
            if goal[b] == "table":
                return True
            b = goal[b]

    names = [f"b{i}" for i in range(n)]
    while True:
        pick = None
        for b in names:
            looked += 1
            if clear[b] and not done(b) and (
                goal[b] == "table" or (done(goal[b]) and clear[goal[b]])
            ):
                pick = (b, goal[b])
                break
        if pick is None:
            for b in names:
                looked += 1
                if clear[b] and not done(b) and pos[b] != "table":
                    pick = (b, "table")
                    break
        if pick is None:
            break
        b, dest = pick
        moves += 1
        if pos[b] != "table":
            clear[pos[b]] = True
        pos[b] = dest
        if dest != "table":
            clear[dest] = False
    # A node per `move_blocks`, `move_one`, `get` and `put`: SeRPE's count for these plans.
    nodes = 3 * moves
    return moves, nodes, looked, rounds


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--work", action="store_true")
    ap.add_argument("--sizes", default="10,100,400")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--runs", type=int, default=21)
    ap.add_argument("--strategy", default="recursive_dfs")
    args = ap.parse_args()

    if args.work:
        print(f"{'blocks':>6} {'moves':>6} {'nodes':>6} {'looked at':>10} {'rounds':>8}"
              f" {'per node':>9}")
        for n in [int(s) for s in args.sizes.split(",")]:
            moves, nodes, looked, rounds = work(n, args.seed)
            print(f"{n:>6} {moves:>6} {nodes:>6} {looked:>10} {rounds:>8}"
                  f" {(looked + rounds) / nodes:>9.1f}")
        return

    with contextlib.redirect_stdout(io.StringIO()):
        import gtpyhop
        from gtpyhop.examples import blocks_htn  # noqa: F401 (declares the domain)

        gtpyhop.set_current_domain(blocks_htn.the_domain)
        gtpyhop.set_recursive_planning(args.strategy)
        gtpyhop.verbose = 0
        gtpyhop.set_verbose_level(0)
    sys.setrecursionlimit(100_000)

    print(f"GTPyhop {gtpyhop.__version__ if hasattr(gtpyhop, '__version__') else '?'}, "
          f"{args.strategy}, seed {args.seed}, median of {args.runs} runs")
    print(f"{'blocks':>6} {'median ms':>10} {'plan':>6}  digest")
    for n in [int(s) for s in args.sizes.split(",")]:
        pos, clear, goal_pos = problem(n, args.seed)
        times = []
        plan = None
        for _ in range(args.runs):
            state = gtpyhop.State("start")
            state.pos = dict(pos)
            state.clear = dict(clear)
            state.holding = {"hand": False}
            goal = gtpyhop.Multigoal("goal")
            goal.pos = dict(goal_pos)
            with contextlib.redirect_stdout(io.StringIO()):
                t0 = time.perf_counter()
                plan = gtpyhop.find_plan(state, [("achieve", goal)])
                times.append(time.perf_counter() - t0)
        if plan is False or plan is None:
            print(f"{n:>6} no plan")
            continue
        digest = hashlib.sha256(repr(plan).encode()).hexdigest()[:12]
        print(f"{n:>6} {statistics.median(times) * 1e3:>10.3f} {len(plan):>6}  {digest}")


if __name__ == "__main__":
    main()
