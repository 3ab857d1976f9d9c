"""Grids of synthesis and evaluation jobs as Ray tasks, gathered in the order a local run gives.

Ray (``pip install ray``) runs each job as a task on whatever cluster ``ray.init`` connected to:
``ray.init()`` starts a local one (``ray.init(num_cpus=2)`` on a small machine), and
``ray.init(address="ray://HEAD:10001")`` (or ``RAY_ADDRESS``) joins a running cluster whose nodes
have this same ``regusc`` package installed. Without a prior ``ray.init``, the first call here
starts a local instance.

- :func:`grid` lists the jobs of tasks × seeds × strategies, in that order;
- :func:`synth_grid` runs them, one Ray task each, and returns one dict per job, in job order:
  :meth:`regusc.SynthResult.to_dict` of what ``regusc.synth`` with the same arguments gives
  locally (only the wall times differ);
- :func:`eval_split` splits one evaluation into seed ranges, one Ray task each, and returns
  :meth:`regusc.EvalResult.to_dict` of the whole, equal to ``Program.eval`` on all the seeds
  at once.

Every result is a function of its job alone (the search and the runs are seeded), so where a
job runs changes nothing but the time it takes.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

try:
    import ray
except ImportError as e:  # pragma: no cover - depends on the environment
    raise ImportError("regusc.distributed needs Ray: pip install ray") from e

import regusc

__all__ = ["SynthJob", "eval_split", "grid", "synth_grid"]


@dataclass(frozen=True)
class SynthJob:
    """One ``regusc.synth`` call: ``env``, ``task``, ``seed``, ``strategy`` and further options."""

    env: str
    task: str
    seed: int = 0
    strategy: str = "regus"
    options: dict[str, Any] = field(default_factory=dict)

    def run(self) -> dict[str, Any]:
        """The job run here, in this process."""
        return regusc.synth(
            env=self.env, task=self.task, seed=self.seed, strategy=self.strategy, **self.options
        ).to_dict()


def grid(
    tasks: Iterable[tuple[str, str]],
    seeds: Iterable[int] = (0,),
    strategies: Iterable[str] = ("regus",),
    **options: Any,
) -> list[SynthJob]:
    """The jobs of ``tasks`` (``(env, task)`` pairs) × ``seeds`` × ``strategies``, in that order,
    each with ``options`` (the keywords of ``regusc.synth``)."""
    seeds, strategies = list(seeds), list(strategies)
    return [
        SynthJob(env, task, seed, strategy, dict(options))
        for env, task in tasks
        for seed in seeds
        for strategy in strategies
    ]


@ray.remote
def _synth(job: SynthJob) -> dict[str, Any]:
    return job.run()


@ray.remote
def _eval(
    source: str, env: str, name: str | None, lib: list[str], task: str | None, seeds: list[int]
) -> dict[str, Any]:
    program = regusc.compile(source, env=env, name=name, lib=lib)
    return program.eval(task, seeds=seeds).to_dict()


def _connect() -> None:
    if not ray.is_initialized():
        ray.init()


def synth_grid(jobs: Sequence[SynthJob], *, cpus_per_job: int = 1) -> list[dict[str, Any]]:
    """Run every job as a Ray task; the results come in the order of ``jobs``.

    Each task reserves ``cpus_per_job`` of the cluster's CPUs, and a job that does not name its
    ``threads`` searches with that many (so that a search timed against a budget gets the cores
    it would have alone). Check the arguments first (unknown domains, tasks and options are a
    ``ValueError`` or a ``TypeError`` here, before anything is sent)."""
    if cpus_per_job < 1:
        raise ValueError("cpus_per_job must be at least 1")
    for job in jobs:
        if job.task not in regusc.tasks(job.env):
            raise ValueError(
                f"unknown task `{job.task}` of {job.env}: the tasks are "
                + ", ".join(regusc.tasks(job.env))
            )
    _connect()
    remote = _synth.options(num_cpus=cpus_per_job)
    sized = [
        job
        if "threads" in job.options
        else SynthJob(job.env, job.task, job.seed, job.strategy, {**job.options, "threads": cpus_per_job})
        for job in jobs
    ]
    return ray.get([remote.remote(job) for job in sized])


def eval_split(
    source: str,
    env: str,
    task: str | None = None,
    *,
    seeds: Sequence[int] = range(1000),
    parts: int | None = None,
    name: str | None = None,
    lib: Sequence[str] = (),
) -> dict[str, Any]:
    """Evaluate ``source`` on ``seeds`` split into ``parts`` consecutive ranges (default: one
    per CPU of the cluster), one Ray task each; the merged result equals ``Program.eval`` on all
    the seeds in one process (the same lists, the same figures, to the last bit)."""
    # Compile here first: a bad program is a CompileError before any task is sent.
    program = regusc.compile(source, env=env, name=name, lib=list(lib))
    seeds = list(seeds)
    _connect()
    if parts is None:
        parts = max(1, int(ray.cluster_resources().get("CPU", 1)))
    if parts < 1:
        raise ValueError("parts must be at least 1")
    size = -(-len(seeds) // parts) if seeds else 1
    chunks = [seeds[k : k + size] for k in range(0, len(seeds), size)] or [[]]
    results = ray.get(
        [_eval.remote(source, program.env, name, list(lib), task, chunk) for chunk in chunks]
    )
    return _merge(results)


def _merge(results: list[dict[str, Any]]) -> dict[str, Any]:
    """One evaluation's dict from its parts', the figures computed as ``Program.eval`` does:
    sums in seed order, the population standard deviation."""
    out: dict[str, Any] = {"task": results[0]["task"]}
    for key in ("seeds", "rewards", "steps", "skills", "terminated_by", "successes"):
        out[key] = [x for r in results for x in r[key]]
    n = max(len(out["rewards"]), 1)
    total = 0.0
    for r in out["rewards"]:
        total += r
    mean = total / n
    var = 0.0
    for r in out["rewards"]:
        var += (r - mean) * (r - mean)
    out["mean_reward"] = mean
    out["std_reward"] = math.sqrt(var / n)
    out["success_rate"] = sum(out["successes"]) / n
    return out
