#!/usr/bin/python3
"""Stress benchmark of the cell's start-up and shut-down (a program, not a test).

Starts the whole cell (cell-sim, cell-sensor, cell-motion, cell-force, cell-learn) on ONE
DDS domain, runs a task and a learn request through cellctl as the demo does, stops every
process with SIGTERM, and does it again, --cycles times. A fresh cell on the domain of a
cell just stopped is what made the demo fail inside Fast DDS (a reader aborting in
ReaderPool::init_shared_segment, a request lost without a word).

Counted per cycle, each a failure of the middleware or of the services, not of the
assembly: a process that did not become ready, died, aborted or did not exit 0 on SIGTERM;
an assertion or uncaught exception in a log; a task request with no final status; a learn
request with no answer. The task's own outcome (succeeded or not) is reported apart.
Prints a line per failure and a summary; --json writes every cycle's record.
"""
import argparse
import json
import os
import re
import signal
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cellproc  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
SERVICES = cellproc.SERVICES + ("cell-learn",)
CRASH = re.compile(r"Assertion .* failed|terminate called|Segmentation fault|Aborted|AddressSanitizer")


def cycle(args, k, out):
    """One start, task, learn request and stop. Returns the cycle's record."""
    log_dir = os.path.join(out, "logs", "cycle-%03d" % k)
    rec = {"cycle": k, "failures": []}
    t0 = time.monotonic()
    cell = cellproc.Cell(args.build, args.config, log_dir, domain=args.domain, services=SERVICES,
                         state_dir=os.path.join(out, "state"))
    try:
        for name in SERVICES:
            cell.start_one(name)
        ready = cell.cellctl("wait-ready", "--timeout", "30")
        rec["ready_s"] = round(time.monotonic() - t0, 3)
        if ready.returncode != 0:
            rec["failures"].append("not ready: " + (ready.stdout + ready.stderr).strip())
        else:
            # up 2 mm and back, alternating, so that every cycle's task moves the arm
            z = 0.067 if k % 2 == 0 else 0.065
            task = cell.task("move", timeout=30, x=0.55, y=0.0, z=z, theta=0.0, speed=0.05)
            rec["task"] = task["state"]
            rec["task_reason"] = task["reason"]
            if task["state"] not in ("succeeded", "failed", "aborted", "rejected"):
                rec["failures"].append("task unanswered: " + task["reason"])
            elif "task_id" in task:
                learn = cell.cellctl("learn", str(task["task_id"]), timeout=60)
                answer = (learn.stdout + learn.stderr).strip()
                rec["learn"] = answer
                if not (answer.startswith("learnt") or answer.startswith("not learnt")):
                    rec["failures"].append("learn request unanswered: " + answer)
    finally:
        died = {name: p.returncode for name, p in cell.procs.items() if p.poll() is not None}
        codes = cell.stop()
    for name, code in codes.items():
        if name in died:
            rec["failures"].append("%s died during the cycle (exit %s)" % (name, died[name]))
        elif code != 0:
            rec["failures"].append("%s exited %s on SIGTERM" % (name, code))
    for name in SERVICES:
        path = os.path.join(log_dir, name + ".log")
        if not os.path.exists(path):
            continue
        with open(path, errors="replace") as f:
            for line in f:
                if CRASH.search(line):
                    rec["failures"].append("%s: %s" % (name, line.strip()[:200]))
                    break
    rec["seconds"] = round(time.monotonic() - t0, 3)
    if not rec["failures"] and not args.keep_logs:
        for name in os.listdir(log_dir):
            os.remove(os.path.join(log_dir, name))
        os.rmdir(log_dir)
    return rec


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default=os.path.join(ROOT, "build"), help="build tree (default build/)")
    p.add_argument("--cycles", type=int, default=200, help="starts and stops of the cell (default 200)")
    p.add_argument("--config", default=os.path.join(ROOT, "deploy", "config", "cell-sim.yaml"))
    p.add_argument("--profiles", help="DDS profiles (default: the services' default, BUILD/deploy/dds/profiles.xml)")
    p.add_argument("--domain", type=int, default=None, help="the one domain of every cycle (default from the pid)")
    p.add_argument("--out", default=os.path.join(ROOT, "out", "stress"))
    p.add_argument("--json", help="write every cycle's record to this file")
    p.add_argument("--keep-logs", action="store_true", help="keep the logs of cycles without failure")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    args = p.parse_args()
    # SIGTERM unwinds like Ctrl-C, so that the running cycle stops the cell it started
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    if args.cycles < 1:
        p.error("--cycles: expected a whole number >= 1, got %d" % args.cycles)
    if args.domain is None:
        args.domain = cellproc.private_domain()
    elif not 0 <= args.domain <= 232:
        p.error("--domain: expected a DDS domain id in [0, 232], got %d" % args.domain)
    for name in SERVICES + ("cellctl",):
        if not os.access(os.path.join(args.build, "services", name), os.X_OK):
            p.error("--build: %s has no services/%s (build the cell first: scripts/build)" % (args.build, name))
    if args.profiles:
        if not os.path.isfile(args.profiles):
            p.error("--profiles: no such file: %s" % args.profiles)
        os.environ["FASTDDS_DEFAULT_PROFILES_FILE"] = os.path.abspath(args.profiles)
    os.makedirs(args.out, exist_ok=True)

    records, failed, t0 = [], 0, time.monotonic()
    outcomes = {}
    for k in range(1, args.cycles + 1):
        rec = cycle(args, k, args.out)
        records.append(rec)
        outcomes[rec.get("task", "none")] = outcomes.get(rec.get("task", "none"), 0) + 1
        if rec["failures"]:
            failed += 1
            for f in rec["failures"]:
                print("cycle %d: %s" % (k, f), flush=True)
        if args.json:  # after every cycle: an interrupted run keeps what it measured
            with open(args.json + ".tmp", "w") as f:
                json.dump({"domain": args.domain, "cycles": records}, f, indent=1)
            os.replace(args.json + ".tmp", args.json)
        if not args.quiet:
            elapsed = time.monotonic() - t0
            left = elapsed / k * (args.cycles - k)
            print("stress: %d/%d cycles, %d with failures, %.0f s elapsed, about %.0f s left" % (
                k, args.cycles, failed, elapsed, left), file=sys.stderr, flush=True)
    ready = sorted(r["ready_s"] for r in records if "ready_s" in r)
    print("profiles: %s" % os.environ.get("FASTDDS_DEFAULT_PROFILES_FILE", "the services' default"))
    print("domain %d, %d cycles in %.0f s: %d with failures" % (args.domain, args.cycles,
                                                                 time.monotonic() - t0, failed))
    print("task outcomes: " + ", ".join("%s %d" % kv for kv in sorted(outcomes.items())))
    if ready:
        print("start to ready: median %.2f s, max %.2f s" % (ready[len(ready) // 2], ready[-1]))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
