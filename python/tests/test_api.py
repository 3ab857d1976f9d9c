"""check, compile, Program.run and Program.eval: types and values, against the CLI's figures."""

import pytest

import regusc
from conftest import NEVER_OPENS, read

FIG5B = """
while (not present(marker)) {
    while (not present(marker)) {
        if (leftIsClear()) turnLeft();
        if (not frontIsClear()) turnRight();
        move();
    } pickUp(marker);
}; pickUp(marker);
"""


def test_the_package_docstring_examples_hold():
    import doctest

    failed, tried = doctest.testmod(regusc)
    assert tried >= 3 and failed == 0


def test_domains_and_tasks():
    assert regusc.domains() == ["karel", "minigrid", "highway", "fetch", "ant"]
    assert regusc.tasks("karel")[:2] == ["stairClimber", "fourCorners"]
    assert "lockedRoom" in regusc.tasks("minigrid")
    with pytest.raises(ValueError, match="unknown environment `kerel`.*did you mean `karel`"):
        regusc.tasks("kerel")


def test_check_clean_program_has_no_diagnostics():
    assert regusc.check(FIG5B, env="karel") == []


def test_check_reports_every_error_with_place_and_hint():
    source = "turnleft();\nmove();\npickUp(door);\n"
    ds = regusc.check(source, env="karel", name="bad.regus")
    assert [d.code for d in ds] == ["E0101", "E0103"]
    first = ds[0]
    assert isinstance(first, regusc.Diagnostic)
    assert (first.code, first.severity, first.is_error) == ("E0101", "error", True)
    assert first.message == "unknown skill or procedure `turnleft`"
    assert (first.line, first.column, first.end_line, first.end_column) == (1, 1, 1, 9)
    assert first.hint == "did you mean `turnLeft`?"
    assert first.file == "bad.regus"
    assert "bad.regus:1:1" in first.rendered and "E0101" in str(first)
    assert (ds[1].line, ds[1].column, ds[1].hint) == (3, 8, "the objects are `marker`")
    assert "E0101" in repr(first)


def test_check_without_env_and_without_import():
    ds = regusc.check("move();")
    assert ds and all(d.is_error for d in ds)


def test_compile_raises_compile_error_with_diagnostics():
    with pytest.raises(regusc.CompileError) as e:
        regusc.compile("turnleft();", env="karel")
    assert isinstance(e.value, ValueError)
    assert [d.code for d in e.value.diagnostics] == ["E0101"]
    assert "did you mean `turnLeft`?" in str(e.value)


def test_compile_unknown_env_is_value_error():
    with pytest.raises(ValueError, match="unknown environment `nope`"):
        regusc.compile("move();", env="nope")
    with pytest.raises(ValueError, match="unknown environment"):
        regusc.check("move();", env="nope")


def test_program_properties():
    p = regusc.compile(FIG5B, env="karel", name="cleanHouse.regus")
    assert isinstance(p, regusc.Program)
    assert (p.env, p.name, p.source) == ("karel", "cleanHouse.regus", FIG5B)
    assert "cleanHouse" in p.tasks and p.warnings == []
    assert "karel" in repr(p)


def test_run_matches_the_cli(programs):
    # README: `regusc run programs/karel/maze.regus --env karel --seed 3`
    p = regusc.compile(read(programs / "karel/maze.regus"), env="karel", name="maze.regus")
    r = p.run(seed=3)
    assert isinstance(r, regusc.RunResult)
    assert (r.reward, r.steps, r.skills, r.terminated_by) == (1.0, 57, 32, "goal")
    assert (r.task, r.seed, r.success) == ("maze", 3, True)
    assert isinstance(r.reward, float) and isinstance(r.steps, int)


def test_run_default_seed_and_task_argument():
    p = regusc.compile(FIG5B, env="karel")
    assert p.run("cleanHouse").seed == 0
    assert p.run("cleanHouse") == p.run("cleanHouse", seed=0)
    assert p.run("cleanHouse", seed=7).reward == 1.0  # the crate's doc test


def test_run_errors_are_value_errors():
    p = regusc.compile(FIG5B, env="karel")
    with pytest.raises(ValueError, match="no task given"):
        p.run()
    with pytest.raises(ValueError, match="unknown task `mase` of karel: did you mean `maze`"):
        p.run("mase")
    with pytest.raises(ValueError, match="not both"):
        p.run("maze", seed=1, world=regusc.world("karel", "maze", 1))


def test_run_from_a_world_equals_the_seeded_run(programs):
    p = regusc.compile(read(programs / "karel/maze.regus"), env="karel", name="maze.regus")
    for seed in (0, 3, 11):
        text = regusc.world("karel", "maze", seed)
        w = p.run(world=text)
        s = p.run(seed=seed)
        assert w.seed is None
        assert (w.reward, w.steps, w.skills, w.terminated_by) == (
            s.reward,
            s.steps,
            s.skills,
            s.terminated_by,
        )


def test_bad_world_is_a_world_error():
    p = regusc.compile(FIG5B, env="karel")
    with pytest.raises(regusc.WorldError) as e:
        p.run("cleanHouse", world="this is not a world\n")
    assert e.value.diagnostics and e.value.diagnostics[0].is_error


def test_eval_matches_the_cli(programs):
    # README: `regusc eval programs/karel/topOff.leftwall.regus --env karel --seeds 0..1000`
    p = regusc.compile(read(programs / "karel/topOff.leftwall.regus"), env="karel")
    e = p.eval("topOff", seeds=range(1000))
    assert isinstance(e, regusc.EvalResult)
    assert (e.task, e.episodes, len(e)) == ("topOff", 1000, 1000)
    assert e.success_rate == pytest.approx(0.924)
    assert e.mean_reward == pytest.approx(0.95, abs=5e-5)
    assert e.std_reward == pytest.approx(0.1762, abs=5e-5)
    assert e.terminated_by.count("fuel") == 76 and e.terminated_by.count("goal") == 924
    assert e.seeds == list(range(1000))
    assert len(e.rewards) == len(e.steps) == len(e.skills) == len(e.successes) == 1000


def test_eval_is_the_runs_in_seed_order_whatever_the_threads(programs):
    p = regusc.compile(read(programs / "karel/topOff.leftwall.regus"), env="karel")
    seeds = [5, 3, 900, 3, 41]
    one = p.eval("topOff", seeds=seeds, threads=1)
    many = p.eval("topOff", seeds=seeds, threads=2)
    assert (one.rewards, one.steps, one.terminated_by) == (
        many.rewards,
        many.steps,
        many.terminated_by,
    )
    assert one.seeds == seeds
    runs = [p.run("topOff", seed=s) for s in seeds]
    assert one.rewards == [r.reward for r in runs]
    assert one.steps == [r.steps for r in runs]
    assert one.successes == [r.success for r in runs]


def test_eval_default_seeds_and_task_from_name(programs):
    p = regusc.compile(read(programs / "karel/maze.regus"), env="karel", name="maze.regus")
    e = p.eval()
    assert e.seeds == list(range(1000)) and e.success_rate == 1.0
    with pytest.raises(ValueError, match="at least 1"):
        p.eval(threads=0)


@pytest.mark.parametrize(
    "env, path, task, seeds",
    [
        ("minigrid", "minigrid/lockedRoom.regus", "lockedRoom", range(1, 51)),
        ("highway", "highway/highway.regus", "highway", range(0, 4)),
        ("ant", "ant/antU.regus", "antU", range(0, 4)),
        ("fetch", "fetch/artifact/pickAndPlace.regus", "pickAndPlace", range(0, 4)),
    ],
)
def test_every_domain_runs(programs, env, path, task, seeds):
    file = programs / path
    p = regusc.compile(read(file), env=env, name=str(file), lib=[file.parent / "lib", file.parent])
    assert p.env == env
    e = p.eval(task, seeds=seeds)
    assert e.episodes == len(seeds)
    r = p.run(task, seed=seeds[0])
    assert r.reward == e.rewards[0] and r.terminated_by == e.terminated_by[0]
    # The seed decides: the same seed gives the same run.
    assert p.run(task, seed=seeds[0]).steps == r.steps


def test_keyboard_interrupt_stops_a_long_eval(programs):
    import _thread
    import threading
    import time

    # Highway's episodes are long (30 one-second skills among 20 cars).
    p = regusc.compile(read(programs / "highway/highway.regus"), env="highway")
    start = time.monotonic()
    p.eval("highway", seeds=range(40))
    per_seed = (time.monotonic() - start) / 40
    seeds = range(int(60 / per_seed))  # about a minute of work
    timer = threading.Timer(0.3, _thread.interrupt_main)
    start = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            p.eval("highway", seeds=seeds)
    finally:
        timer.cancel()
    assert time.monotonic() - start < 15


def test_eval_releases_the_gil(programs):
    import threading
    import time

    p = regusc.compile(read(programs / "highway/highway.regus"), env="highway")
    start = time.monotonic()
    p.eval("highway", seeds=range(40))
    per_seed = (time.monotonic() - start) / 40
    seeds = range(max(40, int(1.0 / per_seed)))  # about a second of work
    started = threading.Event()
    out = []

    def work():
        started.set()
        out.append(p.eval("highway", seeds=seeds))

    t = threading.Thread(target=work)
    t.start()
    started.wait()
    count = 0
    while t.is_alive():
        count += 1  # Python runs here only while the evaluation does not hold the GIL
    t.join()
    assert out and out[0].episodes == len(seeds)
    assert count > 10_000


def test_body_selects_the_robot_as_the_cli_does(programs):
    # `regusc eval ... --body mujoco`: a program that grasps with the default gripper's one close
    # and never opens fails MuJoCo's fingers; the artifact's program opens first and succeeds with
    # both (bench/fetch.md).
    shipped = regusc.compile(NEVER_OPENS, env="fetch")
    artifact = regusc.compile(read(programs / "fetch/artifact/pickAndPlace.regus"), env="fetch")
    seeds = range(8)
    assert shipped.eval("pickAndPlaceNoSlip", seeds=seeds).success_rate == 1.0
    assert shipped.eval("pickAndPlaceNoSlip", seeds=seeds, body="rapier").success_rate == 1.0
    assert shipped.eval("pickAndPlaceNoSlip", seeds=seeds, body="mujoco").success_rate == 0.0
    assert artifact.eval("pickAndPlaceNoSlip", seeds=seeds, body="mujoco").success_rate >= 0.75
    run = artifact.run("pickAndPlaceNoSlip", seed=3, body="mujoco")
    assert run.reward == artifact.eval("pickAndPlaceNoSlip", seeds=[3], body="mujoco").rewards[0]
    # The quadruped walks a move of 0.15 s (the artifact's), farther than the planar robot's 0.1 m.
    ant = regusc.compile(read(programs / "ant/antS.regus"), env="ant")
    planar = ant.run("antU", seed=0)
    legged = ant.run("antU", seed=0, body="quadruped")
    assert legged.steps < planar.steps
    with pytest.raises(ValueError, match="mujoco"):
        artifact.run("pickAndPlace", body="mujo")
    karel = regusc.compile(read(programs / "karel/cleanHouse.regus"), env="karel")
    with pytest.raises(ValueError, match="one body"):
        karel.run("cleanHouse", body="planar")
