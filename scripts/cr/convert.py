#!/usr/bin/env python3
"""Converts the UPOM authors' chargeable-robot problems into the data our `cr` domain reads.

Their problems (`domains/fetch/problems/auto/problemN_fetch.py` in `patras91/rae_release`) are
Python modules: a table of command durations, a function that fills in the state and the rigid
variables, and the tasks by the tick they arrive at. This script runs each module against
stand-ins for the names it imports (nothing of the authors' code is needed or copied), reads
what it set, and writes one block per problem to `domains/data/cr.txt`:

    problem N
    locations 1 2 3 4
    edge 1 3            (each undirected edge once, as their EDGES lists them both ways)
    robot r1 at 2 charge 4 load nil
    charger at 1        (or `charger on r2`)
    object o1 at 4      (or `at unknown`)
    container 4 o1      (what `perceive` will find: their `containers`)
    cost move 10        (their DURATION.COUNTER, one line per command)
    task 5 fetch r1 o1
    task 10 emergency r1 2 1
    end

Usage: scripts/cr/convert.py DIR_OF_THEIR_PROBLEMS > domains/data/cr.txt
(`fetch github:patras91/rae_release`, then `git --git-dir=... archive HEAD
domains/fetch/problems/auto | tar x` gives the directory.)
"""

import re
import sys
import types
from pathlib import Path

NIL = "nil"
UNK = "Unknown"


def stand_ins():
    """The modules their problems import, with only the names the problems use."""
    timer = types.ModuleType("shared.timer")
    timer.DURATION = types.SimpleNamespace(TIME={}, COUNTER={})
    domain = types.ModuleType("domains.fetch.domain_fetch")
    domain.NIL, domain.UNK = NIL, UNK
    for name in ["shared", "domains", "domains.fetch"]:
        sys.modules[name] = types.ModuleType(name)
    sys.modules["shared.timer"] = timer
    sys.modules["domains.fetch.domain_fetch"] = domain
    return timer


def convert(path, timer):
    source = path.read_text()
    scope = {}
    exec(compile(source, str(path), "exec"), scope)
    state, rv = types.SimpleNamespace(), types.SimpleNamespace()
    scope["SetInitialStateVariables"](state, rv)
    number = int(re.search(r"problem(\d+)", path.name).group(1))
    out = [f"problem {number}", "locations " + " ".join(str(l) for l in rv.LOCATIONS)]
    seen = set()
    for a, ns in rv.EDGES.items():
        for b in ns:
            if (b, a) not in seen and a != b:
                seen.add((a, b))
                out.append(f"edge {a} {b}")
    for r in rv.ROBOTS:
        out.append(f"robot {r} at {state.loc[r]} charge {state.charge[r]} load {state.load[r]}")
    for o, at in state.pos.items():
        where = "unknown" if at == UNK else at
        kind = "charger" if o == "c1" else "object " + o
        placed = "on" if isinstance(at, str) and at.startswith("r") else "at"
        out.append(f"{kind} {placed} {where}")
    for l, inside in state.containers.items():
        for o in inside:
            out.append(f"container {l} {o}")
    for c, v in scope["DURATION"].COUNTER.items():
        out.append(f"cost {c} {v}")
    for tick, tasks in sorted(scope["tasks"].items()):
        for t in tasks:
            out.append(f"task {tick} " + " ".join(str(x) for x in t))
    if scope.get("eventsEnv"):
        raise SystemExit(f"{path}: environment events are not converted")
    out.append("end")
    return number, "\n".join(out)


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    timer = stand_ins()
    problems = []
    for path in Path(sys.argv[1]).glob("problem*_fetch.py"):
        problems.append(convert(path, timer))
    print("# The UPOM authors' chargeable-robot problems (patras91/rae_release at 0e5faff,")
    print("# domains/fetch/problems/auto), written by scripts/cr/convert.py: do not edit;")
    print("# run `scripts/cr/convert.py DIR > domains/data/cr.txt` again.")
    for _, text in sorted(problems):
        print(text)


if __name__ == "__main__":
    main()
