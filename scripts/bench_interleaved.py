#!/usr/bin/env python3
"""Interleaved whole-process timings: each round runs every command once, in the order given,
each after a sync; prints per command the median wall and CPU (user + sys from wait4) in ms and
the median minor page faults. Put a large process between two commands (a Python reference, or
`/usr/bin/python3|-c|b=bytearray(400<<20)`) to time them right after memory was freed.

usage: scripts/bench_interleaved.py ROUNDS "LABEL@ENV=V,ENV2=V2;/path/to/bin|arg|arg" ...
(arguments are separated by |; the ENV part may be empty: "LABEL@;/bin/true"; one warm-up
round is not counted)
"""
import os, statistics, sys, time

rounds = int(sys.argv[1])
commands = []
for spec in sys.argv[2:]:
    label, _, rest = spec.partition("@")
    envs, _, command = rest.rpartition(";")
    env = dict(os.environ)
    for pair in filter(None, envs.split(",")):
        key, value = pair.split("=", 1)
        env[key] = value
    commands.append((label, command.split("|"), env))
times = [[] for _ in commands]
for round in range(rounds + 1):
    for i, (label, argv, env) in enumerate(commands):
        os.sync()
        start = time.perf_counter_ns()
        pid = os.posix_spawn(argv[0], argv, env, file_actions=[(os.POSIX_SPAWN_OPEN, 1, os.devnull, os.O_WRONLY, 0)])
        _, status, usage = os.wait4(pid, 0)
        wall = (time.perf_counter_ns() - start) / 1e6
        if os.waitstatus_to_exitcode(status) != 0:
            sys.exit(f"FAILED: {label}: {' '.join(argv)}")
        if round:
            times[i].append((wall, (usage.ru_utime + usage.ru_stime) * 1e3, usage.ru_minflt))
for (label, _, _), samples in zip(commands, times):
    median = lambda k: statistics.median(s[k] for s in samples)
    print(f"{label:20} wall {median(0):8.2f} ms  cpu {median(1):8.2f} ms  faults {median(2):6.0f}")
