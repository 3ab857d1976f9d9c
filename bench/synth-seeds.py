#!/usr/bin/env python3
"""Tasks x search seeds for `regusc synth` on Karel: found, seconds, rounds, held-out success,
larger-world success and peak memory, written as `bench/synth-seeds.md`.

Dev-only (python3 standard library, GNU time). Usage, from the repository root after
`cargo build --release`:

    python3 bench/synth-seeds.py [--seeds 0..10] [--tasks maze,doorKey] [--out bench/synth-seeds.md]

Each search runs in its own process under `/usr/bin/time -v` (peak resident memory), with the
issue's budgets: 10 s per search, 30 s for doorKey. The programs are kept under
`target/synth-seeds/`, and each is evaluated on 100 worlds of twice and three times the default
size where the task's generator scales (`regusc eval --size N --seeds 0..100`).
"""

import argparse
import json
import os
import re
import subprocess
import sys
import time

TASKS = ["stairClimber", "fourCorners", "topOff", "maze", "cleanHouse", "harvester", "seeder", "doorKey"]
# The default side length of the generators that scale (border included).
SCALES = {"stairClimber": 12, "fourCorners": 12, "topOff": 12, "maze": 8, "harvester": 12, "seeder": 8}
BIN = os.path.join("target", "release", "regusc")


def budget(task):
    return 30 if task == "doorKey" else 10


def synth(task, seed, outdir):
    prog = os.path.join(outdir, f"{task}.{seed}.regus")
    cmd = ["/usr/bin/time", "-v", BIN, "synth", "--env", "karel", "--task", task, "--seed", str(seed),
           "--timeout", str(budget(task)), "--format", "json", "--out", prog]
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.time() - t0
    rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr)
    try:
        d = json.loads(p.stdout)
    except json.JSONDecodeError:
        d = {}
    hold = d.get("holdout") or {}
    general = bool(d.get("found")) and hold.get("success_rate") == 1.0 and \
        (hold.get("larger") or {}).get("success_rate", 1.0) == 1.0
    return {
        "task": task,
        "seed": seed,
        "found": general,
        "seconds": d.get("wall_seconds", wall),
        "rounds": d.get("rounds"),
        "holdout": hold.get("success_rate"),
        "rss_mb": int(rss.group(1)) / 1024 if rss else None,
        "program": prog if d.get("found") else None,
        "larger_holdout": (hold.get("larger") or {}).get("success_rate"),
    }


def evaluate(task, prog, seeds, size=None, annotations=False):
    cmd = [BIN, "eval", prog, "--env", "karel", "--task", task, "--seeds", seeds, "--format", "json"]
    if size:
        cmd += ["--size", str(size)]
    if annotations:
        cmd += ["--check-annotations"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    try:
        return json.loads(p.stdout)
    except json.JSONDecodeError:
        return {}


def larger(task, prog, factor):
    return evaluate(task, prog, "0..100", SCALES[task] * factor).get("success_rate")


def violations(task, prog):
    """Episodes of 1000 fresh seeds (0..1000) on which an annotation of the program is violated."""
    return evaluate(task, prog, "0..1000", annotations=True).get("annotation_violations")


def pct(x):
    return "–" if x is None else f"{100 * x:.1f}%"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", default="0..10")
    ap.add_argument("--tasks", default=",".join(TASKS))
    ap.add_argument("--out", default=os.path.join("bench", "synth-seeds.md"))
    a = ap.parse_args()
    lo, hi = (int(x) for x in a.seeds.split(".."))
    tasks = a.tasks.split(",")
    outdir = os.path.join("target", "synth-seeds")
    os.makedirs(outdir, exist_ok=True)
    rows = []
    started = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    for task in tasks:
        for seed in range(lo, hi):
            r = synth(task, seed, outdir)
            if r["program"] and task in SCALES:
                r["x2"] = larger(task, r["program"], 2)
                r["x3"] = larger(task, r["program"], 3)
            if r["program"]:
                r["violations"] = violations(task, r["program"])
            rows.append(r)
            print(task, seed, r["found"], f'{r["seconds"]:.2f}s', pct(r["holdout"]), pct(r.get("x2")),
                  pct(r.get("x3")), r.get("violations"), f'{r["rss_mb"]:.0f}MB' if r["rss_mb"] else "",
                  file=sys.stderr, flush=True)
    kept_marker = "<!-- kept: written by hand, not by this script -->"
    kept = ""
    if os.path.exists(a.out):
        old = open(a.out).read()
        if kept_marker in old:
            kept = old[old.index(kept_marker):]
    with open(a.out, "w") as f:
        f.write("# `regusc synth` over search seeds: Karel\n\n")
        f.write(f"Written by `python3 bench/synth-seeds.py --seeds {a.seeds}` (release build, started {started}, "
                "2 cores). Budgets: 10 s per search, 30 s for doorKey; every search runs the defaults. `found`: "
                "reward 1 on the search seeds and success on every held-out seed (100000..101000, and the 100 larger "
                "worlds of seeds 300000..300100 where the task scales). "
                "Larger worlds: 100 worlds (seeds 0..100) of 2x and 3x the default side, budget scaled to the area. "
                "Annotation violations: `eval --check-annotations` on seeds 0..1000 (the default size; none of them "
                "is a search, check or held-out seed). "
                "Peak memory: `/usr/bin/time -v`, maximum resident set.\n\n")
        f.write("| task | seed | found | seconds | rounds | held-out success | 2x size | 3x size | "
                "annotation violations (1000 fresh seeds) | peak MB |\n")
        f.write("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|\n")
        for r in rows:
            viol = r.get("violations")
            f.write(f'| {r["task"]} | {r["seed"]} | {"yes" if r["found"] else "no"} | {r["seconds"]:.2f} | '
                    f'{r["rounds"] if r["rounds"] is not None else "–"} | {pct(r["holdout"])} | {pct(r.get("x2"))} | '
                    f'{pct(r.get("x3"))} | {"–" if viol is None else viol} | {r["rss_mb"]:.0f} |\n')
        f.write("\n## Totals\n\n| task | found | mean seconds | max seconds | 2x all solved | 3x all solved | "
                "annotation violations | max peak MB |\n|---|---:|---:|---:|---:|---:|---:|---:|\n")
        for task in tasks:
            rs = [r for r in rows if r["task"] == task]
            found = sum(r["found"] for r in rs)
            secs = [r["seconds"] for r in rs]
            x2 = sum(1 for r in rs if r.get("x2") == 1.0) if task in SCALES else None
            x3 = sum(1 for r in rs if r.get("x3") == 1.0) if task in SCALES else None
            f.write(f"| {task} | {found}/{len(rs)} | {sum(secs) / len(secs):.2f} | {max(secs):.2f} | "
                    f'{"–" if x2 is None else f"{x2}/{len(rs)}"} | {"–" if x3 is None else f"{x3}/{len(rs)}"} | '
                    f'{sum(r.get("violations") or 0 for r in rs)} | {max(r["rss_mb"] or 0 for r in rs):.0f} |\n')
        if kept:
            f.write("\n" + kept)
    print("wrote", a.out, file=sys.stderr)


if __name__ == "__main__":
    main()
