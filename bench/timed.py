#!/usr/bin/env python3
"""Runs a command and prints one line of JSON about it:

    timed.py [--cwd DIR] [--stdout FILE] -- COMMAND ...
    {"wall_s": ..., "cpu_s": ..., "others_cpu_s": ..., "rc": ...}

cpu_s is the CPU time of the command and its children; others_cpu_s the CPU
time every other process of the machine used meanwhile (/proc/stat), which
should be near 0 for a timing to mean anything: on a machine whose cores are
shared, another process slows the timed one down even where the timed one
shows 100 % CPU.
"""
import json
import os
import resource
import subprocess
import sys
import time


def busy_seconds():
    with open("/proc/stat") as f:
        fields = [int(v) for v in f.readline().split()[1:]]
    user, nice, system, idle, iowait, irq, softirq = fields[:7]
    return (user + nice + system + irq + softirq) / os.sysconf("SC_CLK_TCK")


def main():
    args = sys.argv[1:]
    cwd, stdout = None, None
    while args and args[0] != "--":
        if args[0] == "--cwd":
            cwd, args = args[1], args[2:]
        elif args[0] == "--stdout":
            stdout, args = args[1], args[2:]
        else:
            sys.exit(f"timed.py: unknown option {args[0]}")
    command = args[1:]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    busy0, t0 = busy_seconds(), time.perf_counter()
    with open(stdout or os.devnull, "w") as out:
        rc = subprocess.call(command, cwd=cwd, stdout=out, stderr=subprocess.STDOUT)
    wall, busy1 = time.perf_counter() - t0, busy_seconds()
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    print(json.dumps({"wall_s": round(wall, 4), "cpu_s": round(cpu, 3),
                      "others_cpu_s": round(max(0.0, busy1 - busy0 - cpu), 2), "rc": rc}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
