"""regusc.synth: a short search, its figures, determinism, options, and Ctrl-C."""

import _thread
import threading
import time

import pytest

import regusc
from conftest import NEVER_OPENS


def body(source: str) -> str:
    """The program without its header (whose last line has the wall time)."""
    return "\n".join(line for line in source.splitlines() if not line.startswith("//"))


def test_synth_clean_house():
    r = regusc.synth(env="karel", task="cleanHouse")
    assert isinstance(r, regusc.SynthResult)
    assert (r.env, r.task, r.seed) == ("karel", "cleanHouse", 0)
    assert r.found and not r.cancelled and not r.timed_out
    assert r.success_rate == 1.0
    h = r.holdout
    assert h["seeds"] == range(100000, 101000) and h["success_rate"] == 1.0
    assert h["first_failure"] is None
    assert h["larger"] is None  # cleanHouse's map has one size
    assert r.search_seeds[:5] == [0, 1000, 2000, 3000, 4000]
    assert r.source.startswith(
        "// Synthesized by `regusc synth --env karel --task cleanHouse --seed 0`."
    )
    assert "@pre(" in r.source and "import karel;" in r.source
    assert r.rollouts >= 1 and r.rounds >= 1
    assert r.programs_evaluated > 0 and r.environment_steps > 0 and r.wall_seconds > 0
    assert r.curve and r.curve[-1]["best"] == pytest.approx(1.0)
    assert r.curve[-1]["env_steps"] <= r.environment_steps
    # The program is checked and run by the real pipeline.
    p = r.compile()
    assert p.eval(seeds=range(200)).success_rate == 1.0
    assert "cleanHouse" in repr(r)


def test_synth_is_a_function_of_its_seed():
    a = regusc.synth(env="karel", task="stairClimber", seed=3)
    b = regusc.synth(env="karel", task="stairClimber", seed=3, threads=1)
    assert body(a.source) == body(b.source)
    assert (a.programs_evaluated, a.environment_steps) == (b.programs_evaluated, b.environment_steps)
    assert a.search_seeds[0] == 3


def test_synth_options_reach_the_search():
    r = regusc.synth(env="karel", task="topOff", holdout=100, seeds=2, checks=0, larger=10)
    assert r.found and r.holdout["seeds"] == range(100000, 100100)
    larger = r.holdout["larger"]
    assert larger["seeds"] == range(300000, 300010) and larger["success_rate"] == 1.0
    # The default search seed of a larger world comes after the held-out larger ones.
    assert r.search_seeds[:3] == [0, 1000, 300010] and r.check_seeds == []
    none = regusc.synth(env="karel", task="topOff", holdout=10, larger_search=0)
    assert none.search_seeds[:5] == [0, 1000, 2000, 3000, 4000]
    assert 300100 not in none.search_seeds
    # One rollout per round and no rounds of validation but the first.
    one = regusc.synth(env="karel", task="topOff", rollouts=1, rounds=1, holdout=10)
    assert one.rollouts == 1 and one.rounds == 1


def test_synth_bad_arguments():
    with pytest.raises(ValueError, match="unknown task `maz` of karel: did you mean `maze`"):
        regusc.synth(env="karel", task="maz")
    with pytest.raises(ValueError, match="unknown environment"):
        regusc.synth(env="carel", task="maze")
    with pytest.raises(TypeError, match="unexpected keyword argument `rollout`.*`rollouts`"):
        regusc.synth(env="karel", task="maze", rollout=3)
    with pytest.raises(TypeError, match="`pops` must be"):
        regusc.synth(env="karel", task="maze", pops="many")
    with pytest.raises(ValueError, match="timeout"):
        regusc.synth(env="karel", task="maze", timeout=-1)
    with pytest.raises(ValueError, match="unknown strategy"):
        regusc.synth(env="karel", task="maze", strategy="greedy")


def test_synth_timeout_returns_the_best_so_far():
    start = time.monotonic()
    r = regusc.synth(env="karel", task="doorKey", timeout=0.5)
    assert time.monotonic() - start < 10
    assert r.timed_out and not r.cancelled
    assert r.source.startswith("// Synthesized by")


def test_keyboard_interrupt_stops_the_search_with_the_best_so_far():
    # doorKey takes tens of seconds; Ctrl-C (as _thread.interrupt_main raises it) after 0.5 s.
    timer = threading.Timer(0.5, _thread.interrupt_main)
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(regusc.SynthInterrupted) as e:
            regusc.synth(env="karel", task="doorKey")
    finally:
        timer.cancel()
    assert time.monotonic() - start < 10
    assert isinstance(e.value, KeyboardInterrupt)
    r = e.value.result
    assert r.cancelled and r.task == "doorKey"
    assert "before Ctrl-C" in r.source


def test_sketch_option():
    sketch = "import karel;\nwhile (not present(marker)) {\n    ??\n}\n??\n"
    plain = regusc.synth(env="karel", task="fourCorners", sketch=sketch, rounds=1, holdout=50)
    assert plain.found and "put(marker);" in plain.source
    kept = regusc.synth(
        env="karel", task="fourCorners", sketch=sketch, rounds=1, holdout=50, keep_loop_exits=True
    )
    assert not kept.found and kept.programs_evaluated > 0


def test_fetch_starts_from_the_artifacts_sketch():
    # A budget too small to find anything: the best program is the start sketch with its hole
    # filled by nothing, unless start_sketch=False asks for the tree search.
    small = dict(rollouts=1, pops=5, rounds=1, holdout=10)
    started = regusc.synth(env="fetch", task="pickAndPlace", **small)
    assert not started.found
    assert "while (not atGoal(block)) {" in started.source and "    idle();\n}" in started.source
    tree = regusc.synth(env="fetch", task="pickAndPlace", start_sketch=False, **small)
    assert "while (not atGoal(block))" not in tree.source


def test_body_is_the_robot_the_search_and_the_validation_run_with(programs):
    # A pick-and-place program that never opens first, as a sketch without holes: it solves the
    # search seeds with the default gripper, and not with MuJoCo's fingers (closed at reset, two
    # closes to grasp); the header names the body, as `regusc synth --body`.
    sketch = NEVER_OPENS
    small = dict(rollouts=1, pops=5, rounds=1, holdout=10, sketch=sketch)
    assert regusc.synth(env="fetch", task="pickAndPlaceNoSlip", **small).found
    mujoco = regusc.synth(env="fetch", task="pickAndPlaceNoSlip", body="mujoco", **small)
    assert not mujoco.found
    assert "--seed 0 --body mujoco --pops 5`." in mujoco.source.splitlines()[0]
    with pytest.raises(ValueError, match="rapier, mujoco"):
        regusc.synth(env="fetch", task="pickAndPlaceNoSlip", body="nope", **small)
    with pytest.raises(ValueError, match="one body"):
        regusc.synth(env="karel", task="maze", body="planar", rollouts=1)


def test_a_sketch_the_synthesizer_cannot_complete_is_a_compile_error():
    bad = "import karel;\nwhile (frontIsClear() and leftIsClear()) {\n    ??\n}\n"
    with pytest.raises(regusc.CompileError) as e:
        regusc.synth(env="karel", task="maze", sketch=bad)
    assert [d.code for d in e.value.diagnostics] == ["E0510"]
    with pytest.raises(regusc.CompileError) as e:
        regusc.synth(env="karel", task="maze", sketch="import karel; turnleft(); ??")
    assert e.value.diagnostics[0].code == "E0101"


def test_annotations_are_widened_by_default_so_they_hold_on_unseen_seeds():
    # Without the default's search seed of a larger maze, whose runs already reach every state
    # the held-out mazes do: the search seeds alone infer narrower conditions.
    r = regusc.synth(env="karel", task="maze", larger_search=0)
    p = regusc.compile(r.source, name="maze.regus", check_annotations=True)
    e = p.eval(seeds=range(200_000, 200_200))
    assert "annotation" not in e.terminated_by and e.success_rate == 1.0
    narrow = regusc.synth(env="karel", task="maze", widen=False, larger_search=0)
    assert body(narrow.source) != body(r.source)  # the inferred conditions are narrower


def test_selection_and_horizon_options():
    # So small a budget finds no program that drives the whole fuel on every seed.
    base = dict(env="highway", task="highway", max_env_steps=20000, holdout=50, drive_to_fuel=False)
    chosen = regusc.synth(**base)
    artifact = regusc.synth(**base, select=0)
    # The same search either way; selection only picks among its best programs afterwards.
    assert chosen.programs_evaluated == artifact.programs_evaluated
    assert "selection seeds 200000..200200" in chosen.source
    assert "selection seeds" not in artifact.source
    sel = chosen.selection
    assert sel is not None and artifact.selection is None
    assert sel["seeds"] == range(200_000, 200_200) and sel["counted"] == 200
    assert 1 <= sel["candidates"] <= 32 and 0 <= sel["rank"] < sel["candidates"]
    # The chosen program is the best of the candidates on the selection seeds.
    assert sel["mean_reward"] >= sel["first_mean_reward"]
    assert f"{sel['mean_reward']:.3f}" in chosen.source
    assert chosen.to_dict()["selection"]["rank"] == sel["rank"]
    # Also validated on the other density's held-out seeds, as `eval` runs them there.
    (other,) = chosen.companions
    assert other["task"] == "highwaySparse" and other["seeds"] == range(100_000, 100_050)
    sparse = regusc.compile(chosen.source, env="highway").eval(
        task="highwaySparse", seeds=range(100_000, 100_050)
    )
    assert other["mean_reward"] == pytest.approx(sparse.mean_reward)
    assert "of highwaySparse: mean reward" in chosen.source
    assert chosen.to_dict()["companions"][0]["task"] == "highwaySparse"
    staged = regusc.synth(**base, horizons=[10, 20], elite=4, branch_before_ifs=True, branch_else=False)
    assert staged.programs_evaluated > 0
    with pytest.raises(ValueError):
        regusc.synth(**base, horizons=[0])


def test_the_header_names_the_search_settings_given():
    # As `regusc synth`'s header: the command it names finds the program again.
    r = regusc.synth(env="karel", task="stairClimber", seed=3, pops=400, lambda_=0.5)
    assert r.source.startswith(
        "// Synthesized by `regusc synth --env karel --task stairClimber --seed 3"
        " --pops 400 --lambda 0.5`."
    ), r.source.splitlines()[0]
    cli = regusc.synth(env="karel", task="stairClimber", seed=3)
    assert cli.source.startswith(
        "// Synthesized by `regusc synth --env karel --task stairClimber --seed 3`."
    )
