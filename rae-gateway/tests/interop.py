"""Interop with a real Zenoh client: Python's `eclipse-zenoh` against `rae-gateway serve`.

Usage: python interop.py PATH/TO/rae-gateway [ROBOTS] [FIRMWARE]

Starts the gateway with ROBOTS (4) controllers on a loopback port, the last of them the
firmware (the mps2-an386 image FIRMWARE, by default the one `cd firmware && cargo build
--release` builds) booted under QEMU and reached over its UART's TCP socket
(`--controller robotN=tcp:...`), the others engines in process; without qemu-system-arm or the
image, all of them in process, saying so (unless RAE_REQUIRE_QEMU=1: then that fails). Then, as
a Zenoh client:
sends every controller tasks as queries (each reply is its task's outcome) and as puts (their
outcomes come on `rae/<robot>/outcomes`, with the id the client gave), and checks that every
task has exactly one outcome; that a task the gateway cannot read is refused with an error
reply; and that the commands and the trace of a controller someone listens to arrive, in the
domain's names. With the firmware: the board is reset through QEMU's monitor
(`system_reset`) while it acts on a task, and that task still has exactly one reply. Exits 1 on
the first check that fails; prints `interop: N passed, 0 failed`.
"""

import json
import os
import shutil
import subprocess
import sys
import threading
import time

import zenoh

LISTEN = "tcp/127.0.0.1:7471"
UART = 7472
HERE = os.path.dirname(os.path.abspath(__file__))
IMAGE = os.path.join(
    HERE, "../../firmware/target/thumbv7em-none-eabihf/release/rae-firmware"
)


def config():
    c = zenoh.Config()
    c.insert_json5("mode", '"client"')
    c.insert_json5("connect/endpoints", json.dumps([LISTEN]))
    # Loopback only: no multicast scouting.
    c.insert_json5("scouting/multicast/enabled", "false")
    return c


passed = 0


def check(what, ok, detail=""):
    global passed
    if not ok:
        print(f"interop: FAILED {what}: {detail}")
        print(f"interop: {passed} passed, 1 failed")
        sys.exit(1)
    passed += 1
    print(f"ok  {what}")


def qemu(image):
    """The firmware booted under QEMU, its UART0 a TCP server on UART, its monitor on stdin;
    None (saying why) where QEMU or the image is missing, unless RAE_REQUIRE_QEMU=1."""
    missing = None
    if shutil.which("qemu-system-arm") is None:
        missing = "qemu-system-arm is not installed"
    elif not os.path.exists(image):
        missing = f"no firmware image at {image} (cd firmware && cargo build --release)"
    if missing:
        if os.environ.get("RAE_REQUIRE_QEMU") == "1":
            check("the firmware under QEMU", False, missing)
        print(f"interop: skipping the firmware under QEMU: {missing}")
        return None
    return subprocess.Popen(
        ["qemu-system-arm", "-M", "mps2-an386", "-display", "none", "-monitor", "stdio",
         "-semihosting-config", "enable=on,target=native",
         "-serial", f"tcp:127.0.0.1:{UART},server=on,wait=off,nodelay=on",
         "-kernel", image],
        stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True,
    )


def main():
    exe = sys.argv[1]
    robots = int(sys.argv[2]) if len(sys.argv) > 2 else 4
    board = qemu(sys.argv[3] if len(sys.argv) > 3 else IMAGE)
    local = robots - 1 if board else robots
    args = [exe, "serve", "--controllers", str(local), "--listen", LISTEN]
    if board:
        args += ["--controller", f"robot{local}=tcp:127.0.0.1:{UART}"]
    gateway = subprocess.Popen(args, stdout=subprocess.PIPE, text=True)
    try:
        line = gateway.stdout.readline()
        check("the gateway serves", line.startswith(f"gateway: serving {robots}"), line)
        run(robots, board)
    finally:
        gateway.kill()
        gateway.wait()
        if board:
            board.kill()
            board.wait()
    print(f"interop: {passed} passed, 0 failed")


def run(robots, board):
    session = zenoh.open(config())
    outcomes, lock = [], threading.Lock()

    def on_outcome(sample):
        with lock:
            outcomes.append(json.loads(sample.payload.to_string()))

    commands, trace = [], []
    subs = [
        session.declare_subscriber("rae/*/outcomes", on_outcome),
        session.declare_subscriber(
            "rae/robot1/commands",
            lambda s: commands.append(json.loads(s.payload.to_string())),
        ),
        session.declare_subscriber(
            "rae/robot1/trace", lambda s: trace.append(json.loads(s.payload.to_string()))
        ),
    ]
    # The gateway learns who listens from the router's matching status.
    time.sleep(0.5)
    if board:
        # First, while the board's robot is where it started (a task it acts on for a while).
        reset(session, robots - 1, board, outcomes, lock)

    # Puts, each with an id the outcome echoes.
    puts = []
    for r in range(robots):
        for c in ["c2", "c3"]:
            pid = f"py-put-{r}-{c}"
            puts.append(pid)
            task = {"task": "fetch", "args": ["r1", c], "id": pid}
            session.put(f"rae/robot{r}/tasks", json.dumps(task))

    # Queries, all in flight at once (a get returns at once; its replies come later).
    asked = [
        (r, session.get(
            f"rae/robot{r}/tasks",
            payload="fetch(r1, c1)",
            consolidation=zenoh.ConsolidationMode.NONE,
            timeout=20.0,
        ))
        for r in range(robots)
    ]
    for r, replies in asked:
        got = [reply.ok for reply in replies]
        check(f"robot{r}: one reply to its query", len(got) == 1 and got[0] is not None, got)
        o = json.loads(got[0].payload.to_string())
        check(
            f"robot{r}: the reply is its task's outcome",
            o["robot"] == f"robot{r}"
            and o["task"] == {"task": "fetch", "args": ["r1", "c1"]}
            and o["outcome"] in ("accomplished", "failed to address", "failed to accomplish"),
            o,
        )

    # A task the gateway cannot read: refused with an error reply naming the nearest task.
    bad = [reply for reply in session.get(
        "rae/robot0/tasks", payload='{"task": "fecth", "args": ["r1", "c1"]}', timeout=5.0
    )]
    check(
        "a misspelled task is refused",
        len(bad) == 1 and bad[0].err is not None
        and "did you mean `fetch`" in bad[0].err.payload.to_string(),
        [b.err.payload.to_string() if b.err else b.ok for b in bad],
    )

    expected = len(puts) + robots + (1 if board else 0)
    deadline = time.time() + 20
    while time.time() < deadline:
        with lock:
            if len(outcomes) >= expected:
                break
        time.sleep(0.05)
    time.sleep(0.3)  # a doubled outcome would come by now
    with lock:
        ids = [o["id"] for o in outcomes]
    check(f"{expected} outcomes on rae/*/outcomes", len(ids) == expected, outcomes)
    for pid in puts:
        check(f"{pid}: exactly one outcome", ids.count(pid) == 1, ids)
    check("the queries' outcomes are published too", ids.count(None) == robots, ids)
    check(
        "robot1's commands in the domain's names",
        any(c.get("command") == "take" and c.get("args", [None])[0] == "r1" for c in commands),
        commands[:5],
    )
    check("robot1's trace", any("fetch(r1" in t for t in trace), trace[:5])
    for s in subs:
        s.undeclare()
    session.close()


def reset(session, r, board, outcomes, lock):
    """The board reset while it acts on a task: the task still ends once."""
    commands = []
    sub = session.declare_subscriber(
        f"rae/robot{r}/commands", lambda s: commands.append(json.loads(s.payload.to_string()))
    )
    time.sleep(0.5)
    with lock:
        before = len(outcomes)
    replies = session.get(
        f"rae/robot{r}/tasks",
        payload=json.dumps({"task": "fetch", "args": ["r1", "c1"], "id": "reset"}),
        consolidation=zenoh.ConsolidationMode.NONE,
        timeout=30.0,
    )
    deadline = time.time() + 10
    while not commands and time.time() < deadline:
        time.sleep(0.01)
    check(f"robot{r} (the firmware) acts on the task", len(commands) > 0, commands)
    board.stdin.write("system_reset\n")
    board.stdin.flush()
    got = [reply.ok for reply in replies]
    check(f"robot{r}: one reply across the board's reset", len(got) == 1 and got[0], got)
    o = json.loads(got[0].payload.to_string())
    check(
        f"robot{r}: the reply is the task's end",
        o["id"] == "reset" and o["outcome"] in (
            "accomplished", "failed to address", "failed to accomplish"),
        o,
    )
    print(f"    the reset task's end: {o['outcome']} (why: {o['why']})")
    # A board starts numbering its commands again at each boot: an id triggered twice is the
    # new incarnation acting on the task asked again.
    ids = [c["id"] for c in commands if "command" in c]
    check(f"robot{r}: the rebooted board acted on the task again", len(set(ids)) < len(ids), commands)
    time.sleep(0.5)
    with lock:
        ids = [o["id"] for o in outcomes[before:]]
    check("the reset task's outcome is published once", ids == ["reset"], ids)
    sub.undeclare()


if __name__ == "__main__":
    main()
