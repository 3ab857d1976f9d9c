#!/usr/bin/env python3
"""Fidelity of regusc's `highway` domain against the real highway-env: writes bench/highway.md.

    .venv-bench/bin/python bench/highway/compare.py [--seeds N] [--regusc target/release/regusc]
                                                    [--out bench/highway.md] [--save DIR] [--jobs 1]

For each program of programs/highway/ and both tasks (highway, highwaySparse), it runs the reference
(reference.py's functions, in-process, the real highway-env) on seeds 0..N and
`regusc eval PROGRAM --env highway --task T --seeds 0..N --format json` (once with --threads 1, whose
results and wall time are used, and once with the default thread count, for the timing only), then
tabulates per program x task:

- mean reward +- standard error on each side, the difference, Welch's t-test (two-sided p) and the
  difference in units of its standard error;
- the crash rate on each side, the two-proportion z-test (two-sided p);
- "within sampling error" = both p >= 0.01;
- episodes per second on each side and their ratio.

Then, unless --no-per-seed, a per-seed check: the reference's initial scenes for seeds 0..N are exported
as regusc world files (reference.export_worlds) and run by `regusc eval --worlds`; with identical dynamics
every episode agrees exactly (reward, crash, skills).

If the regusc binary is missing or does not support highway yet, the regusc columns say so and the
reference side is still written. --reference-from DIR reuses the per-seed results a --save DIR run wrote.
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import math
import os
import platform
import shlex
import shutil
import subprocess
import sys
import time
from concurrent.futures import ProcessPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
sys.dont_write_bytecode = True  # no __pycache__ in bench/highway/

import reference  # noqa: E402

PROGRAMS = [
    "programs/highway/highway.artifact.regus",
    "programs/highway/highway.idle.regus",
    "programs/highway/highway.rightFaster.regus",
    "programs/highway/highway.cautious.regus",
]
TASKS = ["highway", "highwaySparse"]
ALPHA = 0.01


# ---------------------------------------------------------------------------------------------------
# Statistics (no scipy: the regularized incomplete beta for Student's t, erfc for the normal)

def _betacf(a: float, b: float, x: float) -> float:
    tiny, eps = 1e-300, 3e-16
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = tiny if abs(d) < tiny else d
    d = 1.0 / d
    h = d
    for m in range(1, 10000):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        d = tiny if abs(d) < tiny else d
        c = 1.0 + aa / c
        c = tiny if abs(c) < tiny else c
        d = 1.0 / d
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        d = tiny if abs(d) < tiny else d
        c = 1.0 + aa / c
        c = tiny if abs(c) < tiny else c
        d = 1.0 / d
        de = d * c
        h *= de
        if abs(de - 1.0) < eps:
            break
    return h


def betainc(a: float, b: float, x: float) -> float:
    """Regularized incomplete beta I_x(a, b)."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    lbt = math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log(1.0 - x)
    if x < (a + 1.0) / (a + b + 2.0):
        return math.exp(lbt) * _betacf(a, b, x) / a
    return 1.0 - math.exp(lbt) * _betacf(b, a, 1.0 - x) / b


def t_two_sided_p(t: float, df: float) -> float:
    if math.isinf(t):
        return 0.0
    return betainc(df / 2.0, 0.5, df / (df + t * t))


def mean_var(xs):
    n = len(xs)
    m = sum(xs) / n
    v = sum((x - m) ** 2 for x in xs) / (n - 1) if n > 1 else 0.0
    return m, v


def welch(x1, x2):
    """Welch's t-test: (difference m1 - m2, its standard error, t, df, two-sided p)."""
    n1, n2 = len(x1), len(x2)
    m1, v1 = mean_var(x1)
    m2, v2 = mean_var(x2)
    d = m1 - m2
    s1, s2 = v1 / n1, v2 / n2
    se = math.sqrt(s1 + s2)
    if se == 0.0:
        return d, 0.0, (0.0 if d == 0 else math.inf), float("nan"), (1.0 if d == 0 else 0.0)
    t = d / se
    df = (s1 + s2) ** 2 / ((s1 * s1 / (n1 - 1) if n1 > 1 else 0.0) + (s2 * s2 / (n2 - 1) if n2 > 1 else 0.0))
    return d, se, t, df, t_two_sided_p(t, df)


def two_proportion(k1, n1, k2, n2):
    """Two-proportion z-test with the pooled proportion: (difference p1 - p2, z, two-sided p)."""
    p1, p2 = k1 / n1, k2 / n2
    p = (k1 + k2) / (n1 + n2)
    se = math.sqrt(p * (1 - p) * (1 / n1 + 1 / n2))
    d = p1 - p2
    if se == 0.0:
        return d, 0.0, 1.0
    z = d / se
    return d, z, math.erfc(abs(z) / math.sqrt(2))


# ---------------------------------------------------------------------------------------------------
# The two sides

def run_reference(program: str, task: str, n: int):
    results, st = reference.run_many(os.path.join(ROOT, program), task, range(0, n))
    return program, task, results, st


def run_regusc(binary: str, program: str, task: str, n: int, threads: int | None):
    """Returns (summary dict, None) or (None, reason)."""
    if not os.path.exists(binary):
        return None, f"no binary at {os.path.relpath(binary, ROOT)}"
    cmd = [binary, "eval", os.path.join(ROOT, program), "--env", "highway", "--task", task,
           "--seeds", f"0..{n}", "--format", "json"]
    if threads is not None:
        cmd += ["--threads", str(threads)]
    t0 = time.perf_counter()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, timeout=3600)
    except (OSError, subprocess.TimeoutExpired) as e:
        return None, f"could not run: {e}"
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        msg = (p.stderr.strip().splitlines() or p.stdout.strip().splitlines() or ["(no output)"])[0]
        return None, f"exit {p.returncode}: {msg[:160]}"
    try:
        out = json.loads(p.stdout)
        res = out["results"]
        rewards = [float(r["reward"]) for r in res]
        crashes = sum(1 for r in res if r.get("terminated_by") == "failure")
        steps = [float(r["steps"]) for r in res]
        seeds = [int(r["seed"]) for r in res]
    except (ValueError, KeyError, TypeError) as e:
        return None, f"unreadable JSON output ({e})"
    if sorted(seeds) != list(range(0, n)):
        return None, f"results cover {len(seeds)} seeds, not 0..{n}"
    m, v = mean_var(rewards)
    return {
        "rewards": rewards,
        "mean_reward": m,
        "stderr_reward": math.sqrt(v / len(rewards)) if len(rewards) > 1 else float("nan"),
        "crashes": crashes,
        "crash_rate": crashes / len(res),
        "mean_skills": sum(steps) / len(steps),
        "wall": wall,
        "episodes_per_s": len(res) / wall if wall > 0 else float("nan"),
        "reported_mean": out.get("mean_reward"),
        "command": " ".join(shlex.quote(os.path.relpath(c, ROOT) if c.startswith(ROOT) else c) for c in cmd),
    }, None


def run_regusc_worlds(binary: str, program: str, task: str, wdir: str, names: dict):
    """regusc eval on the exported world files: ({seed: (reward, crashed, steps)}, None) or (None, reason)."""
    cmd = [binary, "eval", os.path.join(ROOT, program), "--env", "highway", "--task", task,
           "--worlds", wdir, "--format", "json"]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, timeout=3600)
    except (OSError, subprocess.TimeoutExpired) as e:
        return None, f"could not run: {e}"
    if p.returncode != 0:
        msg = (p.stderr.strip().splitlines() or p.stdout.strip().splitlines() or ["(no output)"])[0]
        return None, f"exit {p.returncode}: {msg[:160]}"
    try:
        out = {}
        for r in json.loads(p.stdout)["results"]:
            seed = names[os.path.basename(r["world"])]
            out[seed] = (float(r["reward"]), r.get("terminated_by") == "failure", int(r["steps"]))
    except (ValueError, KeyError, TypeError) as e:
        return None, f"unreadable JSON output ({e})"
    return out, None


# ---------------------------------------------------------------------------------------------------

def versions():
    from importlib.metadata import version

    v = {}
    for pkg in ("highway-env", "gymnasium", "numpy"):
        try:
            v[pkg] = version(pkg)
        except Exception:  # noqa: BLE001
            v[pkg] = "?"
    v["python"] = platform.python_version()
    return v


def fmt_p(p):
    if p != p:
        return "–"
    return f"{p:.3f}" if p >= 0.001 else f"{p:.1e}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=300, help="seeds 0..N (default 300)")
    ap.add_argument("--regusc", default=os.path.join(ROOT, "target", "release", "regusc"))
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "highway.md"))
    ap.add_argument("--save", metavar="DIR", help="also write the per-seed reference results as JSON lines here")
    ap.add_argument("--jobs", type=int, default=1,
                    help="reference episodes in this many processes, one program x task each (default 1; "
                         "more makes the reference's episodes/s a per-process figure under contention)")
    ap.add_argument("--reference-from", metavar="DIR",
                    help="load the reference side from a --save DIR of an earlier run instead of running it "
                         "(its episodes/s are that run's)")
    ap.add_argument("--no-per-seed", action="store_true",
                    help="skip the per-seed check (the reference's initial scenes exported as world files and "
                         "run by regusc with --worlds)")
    ap.add_argument("--programs", nargs="*", default=PROGRAMS)
    ap.add_argument("--tasks", nargs="*", default=TASKS, choices=TASKS)
    a = ap.parse_args(argv)
    n = a.seeds
    combos = [(p, t) for p in a.programs for t in a.tasks]
    started = dt.datetime.now().astimezone()

    # Reference side.
    ref = {}
    if a.reference_from:
        for p, t in combos:
            name = os.path.basename(p).removesuffix(".regus")
            with open(os.path.join(a.reference_from, f"{name}.{t}.jsonl")) as f:
                results = [json.loads(line) for line in f if line.strip()]
            with open(os.path.join(a.reference_from, f"{name}.{t}.summary.json")) as f:
                st = json.load(f)
            if [r["seed"] for r in results] != list(range(0, n)):
                raise SystemExit(f"{a.reference_from}: {name}.{t}.jsonl does not hold seeds 0..{n}")
            ref[(p, t)] = (results, st)
    elif a.jobs > 1:
        with ProcessPoolExecutor(max_workers=a.jobs) as pool:
            futs = [pool.submit(run_reference, p, t, n) for p, t in combos]
            for f in futs:
                p, t, results, st = f.result()
                ref[(p, t)] = (results, st)
                print(f"reference {p} [{t}]: mean {st['mean_reward']:.3f}, crash {st['crash_rate']:.3f}, "
                      f"{st['episodes_per_s']:.2f} ep/s", file=sys.stderr)
    else:
        for p, t in combos:
            _, _, results, st = run_reference(p, t, n)
            ref[(p, t)] = (results, st)
            print(f"reference {p} [{t}]: mean {st['mean_reward']:.3f}, crash {st['crash_rate']:.3f}, "
                  f"{st['episodes_per_s']:.2f} ep/s", file=sys.stderr)
    if a.save and not a.reference_from:
        os.makedirs(a.save, exist_ok=True)
        for (p, t), (results, st) in ref.items():
            name = os.path.basename(p).removesuffix(".regus")
            with open(os.path.join(a.save, f"{name}.{t}.jsonl"), "w") as f:
                for r in results:
                    f.write(json.dumps({k: v for k, v in r.items() if not k.startswith("_")}) + "\n")
            with open(os.path.join(a.save, f"{name}.{t}.summary.json"), "w") as f:
                json.dump(st | {"jobs": a.jobs, "loadavg_end": list(os.getloadavg())}, f, indent=1)

    # regusc side.
    rg, rg_all, missing = {}, {}, {}
    for p, t in combos:
        s1, why = run_regusc(a.regusc, p, t, n, threads=1)
        if s1 is None:
            missing[(p, t)] = why
            print(f"regusc {p} [{t}]: missing ({why})", file=sys.stderr)
            continue
        rg[(p, t)] = s1
        s_all, why_all = run_regusc(a.regusc, p, t, n, threads=None)
        rg_all[(p, t)] = s_all if s_all is not None else why_all

    # Per seed: the reference's own initial scenes, run by regusc from world files.
    per_seed = {}
    if rg and not a.no_per_seed:
        import tempfile

        tmp = tempfile.mkdtemp(prefix="highway-worlds-")
        for t in sorted({t for _, t in combos}):
            wdir = os.path.join(tmp, t)
            names = reference.export_worlds(t, range(0, n), wdir)
            for p, t2 in combos:
                if t2 != t or (p, t) not in rg:
                    continue
                got, why = run_regusc_worlds(a.regusc, p, t, wdir, names)
                per_seed[(p, t)] = (got, why)
        shutil.rmtree(tmp, ignore_errors=True)

    # Markdown.
    v = versions()
    lines = []
    lines.append("# highway fidelity: regusc vs the real highway-env")
    lines.append("")
    cmdline = "python bench/highway/compare.py " + " ".join(shlex.quote(x) for x in (argv if argv is not None else sys.argv[1:]))
    lines.append(f"Written by `{cmdline.strip()}` (run from the repository root in the `.venv-bench` virtual "
                 f"environment) on {started.strftime('%Y-%m-%d %H:%M %Z')}, "
                 f"{os.cpu_count()} cores, load average {', '.join(f'{x:.1f}' for x in os.getloadavg())} at the end.")
    if a.reference_from:
        lines.append("")
        lines.append(f"The reference side was loaded from `{os.path.relpath(os.path.abspath(a.reference_from), ROOT)}` "
                     f"(written by an earlier `compare.py --save` run); its episodes/s are that run's.")
    lines.append("")
    lines.append(f"Reference: highway-env {v['highway-env']}, gymnasium {v['gymnasium']}, numpy {v['numpy']}, "
                 f"Python {v['python']}; `{reference.ENV_ID}` with observation TimeToCollision (horizon 10), "
                 f"lanes_count 8, vehicles_density 1.0 (`highway`) / 0.2 (`highwaySparse`), as the ReGuS artifact "
                 f"configures it; semantics in `bench/highway/reference.py`, environment facts in "
                 f"`bench/highway/NOTES.md`. Seeds 0..{n} on both sides: `env.reset(seed=s)` on the reference side, "
                 f"regusc's own generator (another RNG) on the other, so the first table compares distributions; "
                 f"the per-seed table at the end runs the reference's own scenes through regusc.")
    lines.append("")
    lines.append(f"A row is *within sampling error* when Welch's t-test on the rewards and the two-proportion z-test "
                 f"on the crash rates both give a two-sided p ≥ {ALPHA}. ± is one standard error; "
                 f"Δ/se is the difference in units of its standard error (Welch's t for the reward, z for the crash rate).")
    lines.append("")
    if missing:
        reasons = sorted(set(missing.values()))
        lines.append(f"**The regusc side is missing** for {len(missing)} of {len(combos)} rows: "
                     + "; ".join(f"`{r}`" for r in reasons) + ". Only the reference side is shown there.")
        lines.append("")
    lines.append("| program | task | reference reward | regusc reward | Δ reward | Δ/se | p (Welch) | reference crash | regusc crash | Δ crash | z | p (z) | within sampling error | mean skills ref / regusc |")
    lines.append("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|")
    for p, t in combos:
        results, st = ref[(p, t)]
        name = os.path.basename(p).removesuffix(".regus")
        rr = f"{st['mean_reward']:.3f} ± {st['stderr_reward']:.3f}"
        rc = f"{100 * st['crash_rate']:.1f}% ({st['crashes']})"
        if (p, t) in rg:
            g = rg[(p, t)]
            d, se, tt, df, pw = welch([r["reward"] for r in results], g["rewards"])
            dc, z, pz = two_proportion(st["crashes"], st["episodes"], g["crashes"], len(g["rewards"]))
            ok = "yes" if (pw >= ALPHA and pz >= ALPHA) else "**no**"
            lines.append(
                f"| {name} | {t} | {rr} | {g['mean_reward']:.3f} ± {g['stderr_reward']:.3f} | {d:+.3f} | {tt:+.2f} | {fmt_p(pw)} "
                f"| {rc} | {100 * g['crash_rate']:.1f}% ({g['crashes']}) | {100 * dc:+.1f} pt | {z:+.2f} | {fmt_p(pz)} | {ok} "
                f"| {st['mean_skills']:.2f} / {g['mean_skills']:.2f} |")
        else:
            lines.append(f"| {name} | {t} | {rr} | missing | | | | {rc} | missing | | | | – | {st['mean_skills']:.2f} / – |")
    lines.append("")
    if a.reference_from:
        st0 = next(iter(ref.values()))[1]
        jobs, la = st0.get("jobs", 1), st0.get("loadavg_end")
        how = (f"measured in the saved run ({jobs} process{'es' if jobs > 1 else ''} side by side"
               + (f", load average {', '.join(f'{x:.1f}' for x in la)} at its end" if la else "") + ")")
    else:
        how = ("measured in this run, one Python process per program × task"
               + (f", {a.jobs} of them side by side" if a.jobs > 1 else ""))
    lines.append("Episodes per second. Reference: the wall time of its episodes alone "
                 f"(resets included, imports and env construction excluded), {how}. "
                 "regusc: the wall time of the whole `regusc eval` command (process start and compilation included), "
                 "measured in this run, with `--threads 1` and with the default thread count (one per core).")
    lines.append("")
    lines.append("| program | task | reference ep/s | regusc ep/s, 1 thread | ratio | regusc ep/s, all threads | ratio |")
    lines.append("|---|---|---:|---:|---:|---:|---:|")
    for p, t in combos:
        _, st = ref[(p, t)]
        name = os.path.basename(p).removesuffix(".regus")
        if (p, t) in rg:
            g = rg[(p, t)]
            ga = rg_all.get((p, t))
            if isinstance(ga, dict):
                alls = f"{ga['episodes_per_s']:.1f} | {ga['episodes_per_s'] / st['episodes_per_s']:.0f}×"
            else:
                alls = f"missing ({ga}) | "
            lines.append(f"| {name} | {t} | {st['episodes_per_s']:.2f} | {g['episodes_per_s']:.1f} | "
                         f"{g['episodes_per_s'] / st['episodes_per_s']:.0f}× | {alls} |")
        else:
            lines.append(f"| {name} | {t} | {st['episodes_per_s']:.2f} | missing | | missing | |")
    lines.append("")
    if per_seed:
        lines.append("Per seed, on the same scenes: each reference seed's initial scene (`reference.py "
                     "--export-worlds`: lane, x, speed and IDM exponent of every vehicle, full precision) run by "
                     "`regusc eval --worlds`. With identical dynamics every episode must agree exactly "
                     "(reward, crash, number of skills).")
        lines.append("")
        lines.append("| program | task | same reward | same crash | same skills | all three | first differing seeds (reference → regusc: reward/crash/skills) |")
        lines.append("|---|---|---:|---:|---:|---:|---|")
        for p, t in combos:
            if (p, t) not in per_seed:
                continue
            name = os.path.basename(p).removesuffix(".regus")
            got, why = per_seed[(p, t)]
            if got is None:
                lines.append(f"| {name} | {t} | missing ({why}) | | | | |")
                continue
            results, _ = ref[(p, t)]
            same_r = same_c = same_s = same_all = 0
            diffs = []
            for r in results:
                g = got.get(r["seed"])
                if g is None:
                    diffs.append(f"{r['seed']} (missing)")
                    continue
                sr, sc, ss = r["reward"] == g[0], bool(r["crashed"]) == g[1], r["skills"] == g[2]
                same_r += sr
                same_c += sc
                same_s += ss
                same_all += sr and sc and ss
                if not (sr and sc and ss):
                    fmt = lambda rw, c, k: f"{rw:g}/{'crash' if c else 'ok'}/{k}"
                    diffs.append(f"{r['seed']} ({fmt(r['reward'], r['crashed'], r['skills'])} → {fmt(*g)})")
            m = len(results)
            lines.append(f"| {name} | {t} | {same_r}/{m} | {same_c}/{m} | {same_s}/{m} | {same_all}/{m} | "
                         f"{', '.join(diffs[:5])}{' …' if len(diffs) > 5 else ''} |")
        lines.append("")
    if rg:
        lines.append("regusc commands (with `--threads 1`):")
        lines.append("")
        for (p, t), g in rg.items():
            lines.append(f"- `{g['command']}`")
        lines.append("")
    with open(a.out, "w") as f:
        f.write("\n".join(lines))
    print(f"wrote {os.path.relpath(a.out, ROOT)}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
