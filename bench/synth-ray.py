"""`bench/synth.md` through Ray: the eight Karel tasks × the five strategies as Ray tasks.

The same table as `cargo bench --bench synth` writes (the same cells, the same columns, the
same rules for `found`), with every cell a `regusc.distributed` job instead of a process of the
benchmark's own. On one machine, `--num-cpus 2 --cpus-per-job 2` runs the cells one at a time
with two threads each, as the cargo benchmark does; on a cluster, more cells run at once.

    pip install ./python ray
    python bench/synth-ray.py                           # a local Ray instance of 2 CPUs
    python bench/synth-ray.py --budget 10 --out /tmp/synth.md
    RAY_ADDRESS=ray://HEAD:10001 python bench/synth-ray.py --cpus-per-job 2

The last column (the paper's Table 1 and the artifact's times) is not measured: it is carried
over from the rows of the file being replaced. The hand-written part after the `kept` marker is
kept, as the cargo benchmark keeps it.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import ray

import regusc
import regusc.distributed as rd

STRATEGIES = ["regus", "enum-s+prog", "sket+enum-r", "enum-r", "enum-s"]
KEPT = "<!-- kept: written by hand, not by this benchmark -->"


def references(old: str) -> dict[tuple[str, str], str]:
    """The last column of the table in `old`, by (task, strategy)."""
    out = {}
    for line in old.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 10 and cells[1] in STRATEGIES:
            out[(cells[0], cells[1])] = cells[9]
    return out


def row(r: dict, reference: str) -> str:
    """One cell's row, by `benches/synth.rs`'s rules."""
    rate = (r["holdout"] or {}).get("success_rate")
    held = "–" if rate is None else f"{rate * 100:.1f}%"
    if r["found"]:
        found = "yes" if rate is not None and rate >= 1.0 else "not general"
    else:
        found = "timeout" if r["timed_out"] else "budget"
    secs = f"{r['wall_seconds']:.3f}" if found == "yes" else f"> {r['wall_seconds']:.0f}"
    return (
        f"| {r['task']} | {r['strategy']} | {found} | {secs} | {r['rounds']} | {r['rollouts']} | "
        f"{r['programs_evaluated']} | {r['environment_steps']} | {held} | {reference} |"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--budget", type=float, default=60.0, help="seconds per cell")
    ap.add_argument("--tasks", nargs="*", default=None, help="Karel tasks (default: all eight)")
    ap.add_argument("--strategies", nargs="*", default=STRATEGIES)
    ap.add_argument("--num-cpus", type=int, default=2, help="a local instance's CPUs")
    ap.add_argument("--cpus-per-job", type=int, default=2, help="CPUs (threads) per cell")
    ap.add_argument("--out", type=Path, default=Path(__file__).with_name("synth.md"))
    a = ap.parse_args()

    tasks = a.tasks or regusc.tasks("karel")
    jobs = [
        rd.SynthJob(
            "karel",
            task,
            0,
            strategy,
            {"timeout": a.budget, **({} if strategy == "regus" else {"rounds": 1})},
        )
        for task in tasks
        for strategy in a.strategies
    ]
    if not ray.is_initialized():
        # RAY_ADDRESS, when set, names a running cluster; otherwise a local instance starts.
        ray.init(num_cpus=a.num_cpus, include_dashboard=False, log_to_driver=False)
    cpus = int(ray.cluster_resources().get("CPU", 1))
    started = time.monotonic()
    results = rd.synth_grid(jobs, cpus_per_job=a.cpus_per_job)
    wall = time.monotonic() - started

    old = a.out.read_text(encoding="utf-8") if a.out.exists() else ""
    refs = references(old)
    rows = [
        row({**r, "strategy": j.strategy}, refs.get((j.task, j.strategy), ""))
        for j, r in zip(jobs, results)
    ]
    for line in rows:
        print(line)
    text = (
        "# `regusc synth` on the eight Karel tasks\n\n"
        f"Written by `python bench/synth-ray.py --budget {a.budget:g}` through "
        f"`regusc.distributed` (Ray, {cpus} CPUs, {a.cpus_per_job} per cell and as many threads; "
        f"release build, search seed 0, {wall:.0f} s in all). Each cell has a budget of "
        f"{a.budget:g} s. ReGuS runs the command line's defaults, with rounds of held-out "
        "validation (1000 seeds); the ablations search once. Each cell is a Ray task. `found` is "
        "`yes` for a program of reward 1 on the search seeds that also succeeds on every held-out "
        "seed (100000..101000, leaving out any that joined the search seeds), `not general` when "
        "it fails some, `timeout`/`budget` when none was found; `seconds` is the time to it (`>` "
        "the time spent otherwise); `held-out success` is the kept program's. The last column is "
        "the paper's Table 1 (Python, the authors' machine) and the artifact rebuilt on a 2-core "
        "machine like ours; not measured here.\n\n"
        "| task | strategy | found | seconds | rounds | rollouts | programs | env steps | "
        "held-out success | paper / artifact (s) |\n"
        "|---|---|---|---:|---:|---:|---:|---:|---:|---|\n" + "\n".join(rows) + "\n"
    )
    if KEPT in old:
        text += "\n" + old[old.index(KEPT) :]
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(text, encoding="utf-8")
    print(f"\nwrote {a.out}")


if __name__ == "__main__":
    main()
