"""regusc.distributed on a local Ray instance: the same results, in the same order, as locally."""

import pytest

ray = pytest.importorskip("ray")

import regusc  # noqa: E402
import regusc.distributed as rd  # noqa: E402
from conftest import read  # noqa: E402


@pytest.fixture(scope="module", autouse=True)
def local_ray():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


def without_times(d):
    """A synth result's dict without what depends on the machine's speed."""
    d = dict(d)
    d.pop("wall_seconds")
    d["program"] = "\n".join(line for line in d["program"].splitlines() if " s." not in line)
    d["curve"] = [{k: v for k, v in p.items() if k != "seconds"} for p in d["curve"]]
    return d


def test_grid_order():
    jobs = rd.grid([("karel", "cleanHouse"), ("karel", "stairClimber")], [0, 1], ["regus", "enum-s"])
    assert [(j.task, j.seed, j.strategy) for j in jobs][:3] == [
        ("cleanHouse", 0, "regus"),
        ("cleanHouse", 0, "enum-s"),
        ("cleanHouse", 1, "regus"),
    ]
    assert len(jobs) == 8


def test_synth_grid_equals_the_local_runs():
    jobs = rd.grid(
        [("karel", "cleanHouse"), ("karel", "stairClimber")], seeds=[0, 3], holdout=200
    )
    remote = rd.synth_grid(jobs)
    local = [j.run() for j in jobs]
    assert [r["task"] for r in remote] == ["cleanHouse", "cleanHouse", "stairClimber", "stairClimber"]
    assert [r["seed"] for r in remote] == [0, 3, 0, 3]
    assert [without_times(r) for r in remote] == [without_times(r) for r in local]
    assert all(r["found"] for r in remote)


def test_synth_grid_checks_before_sending():
    with pytest.raises(ValueError, match="unknown task"):
        rd.synth_grid(rd.grid([("karel", "nope")]))
    with pytest.raises(ValueError, match="cpus_per_job"):
        rd.synth_grid(rd.grid([("karel", "maze")]), cpus_per_job=0)


def test_jobs_of_two_cpus_give_the_same_results():
    # A search's result does not depend on its thread count, only its time does.
    jobs = rd.grid([("karel", "topOff"), ("karel", "fourCorners")], holdout=100)
    wide = rd.synth_grid(jobs, cpus_per_job=2)
    assert [without_times(r) for r in wide] == [without_times(j.run()) for j in jobs]


def test_eval_split_equals_one_eval(programs):
    source = read(programs / "karel/topOff.leftwall.regus")
    local = regusc.compile(source, env="karel").eval("topOff", seeds=range(0, 999)).to_dict()
    for parts in (1, 2, 7):
        split = rd.eval_split(source, "karel", "topOff", seeds=range(0, 999), parts=parts)
        assert split == local
    assert local["success_rate"] < 1.0  # a program that fails on some seeds: the lists matter


def test_eval_split_bad_program():
    with pytest.raises(regusc.CompileError):
        rd.eval_split("turnleft();", "karel", "maze", seeds=range(10))
