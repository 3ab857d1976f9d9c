"""ReGuS against a deep-RL baseline (the paper's Figs. 20 and 22): PPO on the same environments.

For every task, regusc synthesizes a program as a user would: a task of a shipped curriculum
(`programs/<env>/curriculum.json`) by `regusc curriculum` (run once per domain through the
binary, `--regusc`), its budget the environment steps of that task and every earlier one it
builds on; a task in no curriculum by `regusc.synth` with its defaults (within `--timeout`);
antW and antPi (no search of their own: the paper evaluates antS's program there) and hookBumps
(the hook's program on the bumpy table) with the program and steps of the task they reuse. The
environment steps (skills applied, over all its runs) are PPO's training budget, capped at 2 million; Stable-Baselines3's
PPO then trains on the task's Gymnasium environment (`regusc.gym`, one skill per action, the
abstract state as observation) and both are measured on the same held-out seeds. The table goes
to `bench/drl.md`.

    pip install ./python stable-baselines3 gymnasium numpy
    python bench/drl.py                          # every task of every domain
    python bench/drl.py --tasks karel:maze minigrid:lockedRoom --episodes 200

Not part of CI: PPO's budget is millions of steps per task.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

import regusc
import regusc.gym as rg

CAP = 2_000_000
HELD_OUT = 100_000  # the first held-out seed, as `regusc synth` validates


def tasks_of(spec: list[str] | None) -> list[tuple[str, str]]:
    if not spec:
        return [(env, task) for env in regusc.domains() for task in regusc.tasks(env)]
    out = []
    for s in spec:
        env, _, task = s.partition(":")
        if task not in regusc.tasks(env):
            raise SystemExit(f"unknown task {s!r}: write ENV:TASK, e.g. karel:maze")
        out.append((env, task))
    return out


ROOT = Path(__file__).resolve().parent.parent
# Tasks with no search of their own: the program of another task, evaluated here.
REUSE = {("ant", "antW"): "antS", ("ant", "antPi"): "antS", ("fetch", "hookBumps"): "hook"}


class Solved:
    """What regusc spent on a task and the program it got."""

    def __init__(self, program, steps: int, wall: float, how: str):
        self.program, self.steps, self.wall, self.how = program, steps, wall, how


def curriculum_of(env: str) -> tuple[Path, list[str]] | None:
    path = ROOT / "programs" / env / "curriculum.json"
    if not path.exists():
        return None
    return path, [t["task"] for t in json.loads(path.read_text(encoding="utf-8"))["tasks"]]


def run_curriculum(a: argparse.Namespace, env: str, cache: dict) -> dict:
    """Every task of `env`'s curriculum: its `Solved` (cumulative steps and seconds), by name."""
    if env in cache:
        return cache[env]
    path, _ = curriculum_of(env)
    out = Path(tempfile.mkdtemp(prefix=f"drl-{env}-"))
    start = time.monotonic()
    done = subprocess.run(
        [a.regusc, "curriculum", str(path), "--out", str(out), "--format", "json", "--keep-going"],
        capture_output=True, text=True, cwd=ROOT,
    )
    wall = time.monotonic() - start
    if not done.stdout.strip():
        raise SystemExit(f"regusc curriculum {path} failed:\n{done.stderr}")
    report = json.loads(done.stdout.strip().splitlines()[-1])
    solved, steps, seconds = {}, 0, 0.0
    for t in report["tasks"]:
        steps += t["environment_steps"]
        seconds += t["seconds"]
        source = (out / f"{t['task']}.regus").read_text(encoding="utf-8")
        program = regusc.compile(source, env, name=f"{t['task']}.regus", lib=[out])
        solved[t["task"]] = Solved(program, steps, seconds, f"curriculum ({t['status']})")
    print(f"{env}: curriculum in {wall:.1f} s", flush=True)
    cache[env] = solved
    return solved


def solve(a: argparse.Namespace, env: str, task: str, cache: dict) -> Solved:
    """regusc's program for `task` and what it cost (see the module's docstring)."""
    target = REUSE.get((env, task), task)
    cur = curriculum_of(env)
    if cur and target in cur[1]:
        s = run_curriculum(a, env, cache)[target]
    elif target != task:
        s = solve(a, env, target, cache)
    else:
        r = regusc.synth(env=env, task=task, seed=a.seed, timeout=a.timeout)
        return Solved(r.compile(), r.environment_steps, r.wall_seconds, "synth")
    how = s.how if target == task else f"{target}'s program"
    return Solved(s.program, s.steps, s.wall, how)


def ppo_success(model, env_id: str, episodes: int) -> tuple[float, float]:
    """PPO's greedy policy on the held-out seeds: success rate and mean return."""
    env = rg.make(env_id)
    wins, returns = 0, []
    for k in range(episodes):
        obs, _ = env.reset(seed=HELD_OUT + k)
        total, done, info = 0.0, False, {}
        while not done:
            action, _ = model.predict(obs, deterministic=True)
            obs, reward, terminated, truncated, info = env.step(int(action))
            total += float(reward)
            done = terminated or truncated
        wins += bool(info.get("success"))
        returns.append(total)
    return wins / episodes, float(np.mean(returns))


COLUMNS = 12


def row_text(row: tuple) -> str:
    env, task, how, steps, wall, rate, ret, budget, capped, ran, pwall, prate, pret = row
    return (
        f"| {env} | {task} | {how} | {steps:,} | {wall:.1f} | {rate:.1%} | {ret:.3f} "
        f"| {budget:,}{'*' if capped else ''} | {ran:,} | {pwall:.1f} | {prate:.1%} | {pret:.3f} |"
    )


def earlier_rows(out: Path) -> dict:
    """The rows of the table already in `out`, by (domain, task)."""
    rows = {}
    if not out.exists():
        return rows
    for line in out.read_text(encoding="utf-8").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells[0] == "domain" or cells[0].startswith("-"):
            continue
        if len(cells) == COLUMNS - 2:
            # A row from before the regusc mean-return column.
            cells.insert(5, "–")
        if len(cells) == COLUMNS - 1:
            # A row from before the column of how regusc got its program: synth.
            cells.insert(2, "synth")
        if len(cells) == COLUMNS:
            rows[(cells[0], cells[1])] = "| " + " | ".join(cells) + " |"
    return rows


def write(a: argparse.Namespace, rows: dict) -> None:
    """The table of `rows` (text by (domain, task)) to `a.out`, in the order of every task, with
    the tasks not measured yet named."""
    lines = [
        "# ReGuS against PPO (`python bench/drl.py`)",
        "",
        f"PPO (Stable-Baselines3, `MlpPolicy`, seed {a.seed}) trains for the environment steps "
        "regusc used to get its program (\"regusc by\": `regusc synth`, or `regusc curriculum` with "
        "the steps of the task and the earlier ones it builds on, or another task's program and "
        f"steps), at most {a.cap:,}; both are measured on the held-out seeds "
        f"{HELD_OUT}..{HELD_OUT + a.episodes}. A budget marked * is capped. PPO collects whole "
        "rollouts of 2048 steps, so it runs at least that many. Wall times are on a shared machine. "
        "Success is the domain's (highway: no crash); the mean return is the episode reward both "
        "maximize (– in rows measured before the column).",
        "",
        "| domain | task | regusc by | regusc steps | regusc s | regusc success | regusc mean return | "
        "PPO budget | PPO steps run | PPO s | PPO success | PPO mean return |",
        "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    every = tasks_of(None)
    order = {k: i for i, k in enumerate(every)}
    for key in sorted(rows, key=lambda k: order.get(k, len(order))):
        lines.append(rows[key])
    missing = [f"{e}:{t}" for e, t in every if (e, t) not in rows]
    if missing:
        lines += [
            "",
            f"**Partial**: {len(rows)} of {len(every)} tasks measured; not yet: {', '.join(missing)}.",
        ]
    a.out.write_text("\n".join(lines) + "\n", encoding="utf-8")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tasks", nargs="*", help="ENV:TASK pairs (default: every task)")
    ap.add_argument("--episodes", type=int, default=100, help="held-out episodes per method")
    ap.add_argument("--cap", type=int, default=CAP, help="PPO's budget at most (env steps)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--timeout", type=float, default=600.0, help="synth's budget per task (s)")
    ap.add_argument("--out", type=Path, default=Path(__file__).with_name("drl.md"))
    ap.add_argument("--regusc", default=os.environ.get("REGUSC", str(ROOT / "target/release/regusc")),
                    help="the regusc binary, for `regusc curriculum` (default: target/release/regusc)")
    ap.add_argument("--fresh", action="store_true",
                    help="start a new table (default: keep the rows of other tasks in --out)")
    a = ap.parse_args()

    from stable_baselines3 import PPO  # imported late: `--help` works without it

    import torch  # PPO's network: one thread, as the rest of the comparison runs

    torch.set_num_threads(1)

    rows = {} if a.fresh else earlier_rows(a.out)
    cache: dict = {}
    for env, task in tasks_of(a.tasks):
        env_id = rg.env_id(env, task)
        r = solve(a, env, task, cache)
        ev = r.program.eval(task, seeds=range(HELD_OUT, HELD_OUT + a.episodes))
        budget = min(r.steps, a.cap)
        start = time.monotonic()
        model = PPO("MlpPolicy", rg.make(env_id), seed=a.seed, verbose=0, device="cpu")
        model.learn(total_timesteps=max(budget, 1))
        ppo_wall = time.monotonic() - start
        ppo_rate, ppo_return = ppo_success(model, env_id, a.episodes)
        # PPO collects whole rollouts (2048 steps each): what it used, at least the budget.
        rows[(env, task)] = row_text(
            (env, task, r.how, r.steps, r.wall, ev.success_rate, ev.mean_reward, budget,
             r.steps > a.cap, model.num_timesteps, ppo_wall, ppo_rate, ppo_return)
        )
        print(f"{env}/{task}: regusc ({r.how}) {ev.success_rate:.1%} in {r.wall:.1f} s, "
              f"PPO {ppo_rate:.1%} in {ppo_wall:.1f} s ({budget} steps)", flush=True)
        # The table so far, after every task: a long run that is stopped keeps its rows.
        write(a, rows)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
