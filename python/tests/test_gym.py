"""regusc.gym: every task of every domain as a Gymnasium environment."""

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import regusc
import regusc.gym as rg

IDS = rg.ids()


def test_every_task_of_every_domain_is_registered():
    expected = sum(len(regusc.tasks(d)) for d in regusc.domains())
    assert len(IDS) == expected == len(set(IDS))
    assert "regusc/Karel-maze-v0" in IDS and "regusc/MiniGrid-lockedRoom-v0" in IDS
    assert "regusc/Highway-highway-v0" in IDS and "regusc/Ant-antU-v0" in IDS
    assert "regusc/Fetch-pickAndPlace-v0" in IDS
    assert all(i in gymnasium.registry for i in IDS)


@pytest.mark.parametrize("env_id", IDS)
def test_env_checker(env_id):
    env = gymnasium.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)
    env.close()


def test_spaces_and_names():
    env = rg.make("regusc/Karel-maze-v0")
    u = env.unwrapped
    assert isinstance(env.action_space, gymnasium.spaces.Discrete)
    assert isinstance(env.observation_space, gymnasium.spaces.MultiBinary)
    assert env.action_space.n == len(u.action_names)
    assert env.observation_space.n == len(u.observation_names)
    assert "move()" in u.action_names and "frontIsClear()" in u.observation_names
    obs, info = env.reset(seed=3)
    assert obs.dtype == np.int8 and obs.shape == (len(u.observation_names),)
    assert env.observation_space.contains(obs)
    assert info["seed"] == 3 and info["steps"] == 0


def test_bad_ids_and_arguments():
    with pytest.raises(ValueError, match="did you mean 'regusc/Karel-maze-v0'"):
        rg.make("regusc/Karel-maz-v0")
    with pytest.raises(ValueError, match="unknown task"):
        rg.ReGuSEnv("karel", "maz")
    with pytest.raises(ValueError, match="render_mode"):
        rg.ReGuSEnv("karel", "maze", render_mode="human")
    env = rg.ReGuSEnv("karel", "maze")
    env.reset(seed=0)
    with pytest.raises(ValueError):
        env.step(env.action_space.n)


def rollout(env_id, seed, actions):
    env = rg.make(env_id)
    env.reset(seed=seed)
    names = env.unwrapped.action_names
    total, last = 0.0, None
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(names.index(a))
        total += reward
        last = (obs.tolist(), terminated, truncated, info)
        if terminated or truncated:
            break
    return total, last


def test_determinism_by_seed():
    actions = ["move()", "turnLeft()", "move()", "move()", "turnRight()", "move()"] * 5
    a = rollout("regusc/Karel-maze-v0", 17, actions)
    b = rollout("regusc/Karel-maze-v0", 17, actions)
    assert a == b
    first = [rg.make("regusc/MiniGrid-lockedRoom-v0").reset(seed=s)[0].tolist() for s in range(20)]
    again = [rg.make("regusc/MiniGrid-lockedRoom-v0").reset(seed=s)[0].tolist() for s in range(20)]
    assert first == again


def test_unseeded_resets_follow_the_first_seed():
    env = rg.make("regusc/Karel-cleanHouse-v0")
    env.reset(seed=5)
    seeds = [env.reset()[1]["seed"] for _ in range(3)]
    env2 = rg.make("regusc/Karel-cleanHouse-v0")
    env2.reset(seed=5)
    assert seeds == [env2.reset()[1]["seed"] for _ in range(3)]


def test_steps_agree_with_the_interpreter():
    """Stepping a straight-line program's skills gives the run's reward and fuel counter."""
    line = ["turnLeft()", "move()", "pickUp(marker)", "move()", "turnRight()", "move()", "move()"]
    source = "import karel;\n" + "\n".join(f"{a};" for a in line)
    program = regusc.compile(source)
    for seed in range(10):
        r = program.run("cleanHouse", seed=seed)
        env = rg.make("regusc/Karel-cleanHouse-v0")
        _, info = env.reset(seed=seed)
        total = info["initial_reward"]
        names = env.unwrapped.action_names
        for a in line:
            _, reward, terminated, truncated, info = env.step(names.index(a))
            total += reward
            if terminated or truncated:
                break
        assert total == pytest.approx(r.reward)
        assert info["steps"] == r.steps


def test_observation_bits_are_the_predicates():
    # present(marker) holds exactly where a program testing it would see it.
    env = rg.make("regusc/Karel-cleanHouse-v0")
    names = env.unwrapped.observation_names
    i = names.index("present(marker)")
    probe = regusc.compile("import karel; if (present(marker)) { pickUp(marker); }")
    for seed in range(30):
        obs, _ = env.reset(seed=seed)
        picked = probe.run("cleanHouse", seed=seed).skills == 1
        assert bool(obs[i]) == picked


def test_fuel_truncates():
    env = rg.make("regusc/Karel-maze-v0")
    env.reset(seed=1)
    turn = env.unwrapped.action_names.index("turnLeft()")
    for _ in range(100_000):
        _, _, terminated, truncated, info = env.step(turn)
        if terminated or truncated:
            break
    assert truncated and not terminated
    assert info["terminated_by"] == "fuel" and info["success"] is False


def test_goal_terminates_with_success():
    # topOff's goal: a random policy is not needed, the library's program reaches it; here we
    # drive the gym with the program's own decisions read off the observation.
    env = rg.make("regusc/Karel-maze-v0")
    u = env.unwrapped
    obs, _ = env.reset(seed=3)
    o = {n: k for k, n in enumerate(u.observation_names)}
    a = {n: k for k, n in enumerate(u.action_names)}
    # The right-hand wall follower of programs/karel/maze.regus, one skill per step.
    for _ in range(1000):
        if obs[o["present(marker)"]]:
            break
        if obs[o["rightIsClear()"]]:
            obs, _, term, trunc, info = env.step(a["turnRight()"])
        if not obs[o["frontIsClear()"]]:
            obs, _, term, trunc, info = env.step(a["turnLeft()"])
        obs, reward, term, trunc, info = env.step(a["move()"])
        if term or trunc:
            break
    assert term and info["terminated_by"] == "goal" and info["success"] is True


@pytest.mark.parametrize("env_id", IDS)
def test_render_ansi(env_id):
    env = rg.make(env_id, render_mode="ansi")
    env.reset(seed=0)
    text = env.render()
    assert isinstance(text, str) and text
    env.step(0)
    assert isinstance(env.render(), str)
    check_env(env.unwrapped)


@pytest.mark.parametrize(
    "env_id",
    ["regusc/Karel-maze-v0", "regusc/MiniGrid-lockedRoom-v0", "regusc/Highway-highway-v0",
     "regusc/Fetch-pickAndPlace-v0", "regusc/Ant-antU-v0"],
)
def test_render_rgb_array(env_id):
    env = rg.make(env_id, render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert isinstance(frame, np.ndarray) and frame.dtype == np.uint8
    assert frame.ndim == 3 and frame.shape[2] == 3 and min(frame.shape[:2]) > 0
    assert max(frame.shape[:2]) <= 1024
    # Something is drawn: not a blank white page.
    assert (frame < 250).any()
    check_env(env.unwrapped)


def test_reset_from_a_world_file_equals_the_seeded_reset():
    env = rg.make("regusc/MiniGrid-lockedRoom-v0")
    u = env.unwrapped
    for seed in (1, 7):
        text = regusc.world("minigrid", "lockedRoom", seed)
        a, _ = env.reset(options={"world": text})
        steps_a = [env.step(k)[:4] for k in (0, 1, 0, 2, 0)]
        b, _ = env.reset(seed=seed)
        steps_b = [env.step(k)[:4] for k in (0, 1, 0, 2, 0)]
        assert a.tolist() == b.tolist()
        assert [(o.tolist(), r, t, tr) for o, r, t, tr in steps_a] == [
            (o.tolist(), r, t, tr) for o, r, t, tr in steps_b
        ]
    assert len(u.action_names) == env.action_space.n


def test_a_world_that_does_not_load_or_fit_is_a_world_error():
    env = rg.make("regusc/Karel-maze-v0")
    with pytest.raises(regusc.WorldError) as e:
        env.reset(options={"world": "no such directive\n"})
    assert e.value.diagnostics[0].is_error and e.value.diagnostics[0].line == 1
    # A world of another task.
    with pytest.raises(regusc.WorldError):
        env.reset(options={"world": regusc.world("karel", "cleanHouse", 0)})
