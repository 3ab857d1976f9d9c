#!/usr/bin/env python3
"""Run ReGuS highway programs in the real highway-env (the Python reference side of the fidelity check).

Dev-only: needs the virtual environment of bench/highway/requirements.txt (see bench/highway/NOTES.md).

    python bench/highway/reference.py PROGRAM.regus --task highway|highwaySparse --seeds A..B [--profile] [--trace]
    python bench/highway/reference.py --export-worlds DIR --task highway|highwaySparse --seeds A..B

prints one JSON line per seed, {"seed", "reward", "crashed", "skills", "stop"}, and a summary on stderr.

The environment is configured as the authors' artifact does (RU-Automated-Reasoning-Group/ReGuS,
Get_Start/highway_general/robot.py and Highway_script/mcts_search_highway.py): `highway-fast-v0` with
observation TimeToCollision (horizon 10), 8 lanes, vehicles_density 1.0 (task `highway`) or 0.2 (task
`highwaySparse`), every other highway-fast-v0 default in force.

Semantics (ReGuS's HighwayRobot / dsl.py, minus the artifact's initial-reward quirk):
- skills laneLeft, idle, laneRight, faster, slower = meta-actions 0..4, one env.step each;
- predicates frontIsClear / leftIsClear / rightIsClear: sum(obs[r, col, 0:3]) == 0 on the last TTC
  observation, col 1 / 0 / 2, r = 2 if speed > 25, 1 if 20 < speed <= 25, else 0 (absolute ego speed);
- reward per skill: 0 if crashed, else 1 if the target lane is the rightmost and lmap(v cos(heading),
  [20, 30], [0, 1]) > 0.9, else 0; the episode's reward is the sum, or -1 once a step terminates (crash);
- fuel: at most 30 skills; `truncated` is ignored;
- a loop iteration that runs no skill stops the run (the state cannot change, it would spin for ever).
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import time
from dataclasses import dataclass, field

# ---------------------------------------------------------------------------------------------------
# Configuration

TASKS = {"highway": 1.0, "highwaySparse": 0.2}
ENV_ID = "highway-fast-v0"
FUEL = 30
HORIZON_BINS = 3  # the artifact's `_3` predicates: the first 3 one-second TTC bins
SKILLS = {"laneLeft": 0, "idle": 1, "laneRight": 2, "faster": 3, "slower": 4}
PREDICATES = {"leftIsClear": 0, "frontIsClear": 1, "rightIsClear": 2}  # TTC lane column


def env_config(task: str) -> dict:
    return {
        "observation": {"type": "TimeToCollision", "horizon": 10},
        "lanes_count": 8,
        "vehicles_density": TASKS[task],
    }


def make_env(task: str):
    import gymnasium
    import highway_env  # noqa: F401  (registers the envs)

    if hasattr(highway_env, "register_highway_envs"):
        highway_env.register_highway_envs()
    env = gymnasium.make(ENV_ID, config=env_config(task))
    cfg = env.unwrapped.config
    # The defaults the comparison relies on (highway-fast-v0); fail loudly if a version changes them.
    expected = {
        "vehicles_count": 20,
        "duration": 30,
        "ego_spacing": 1.5,
        "simulation_frequency": 5,
        "policy_frequency": 1,
        "lanes_count": 8,
        "vehicles_density": TASKS[task],
        "reward_speed_range": [20, 30],
        "other_vehicles_type": "highway_env.vehicle.behavior.IDMVehicle",
        "offroad_terminal": False,
    }
    for k, v in expected.items():
        if cfg[k] != v:
            raise SystemExit(f"reference.py: unexpected highway-env config {k} = {cfg[k]!r} (want {v!r})")
    if cfg["observation"] != {"type": "TimeToCollision", "horizon": 10}:
        raise SystemExit(f"reference.py: observation config is {cfg['observation']!r}")
    return env


# ---------------------------------------------------------------------------------------------------
# Parser for the subset of ReGuS the highway programs use

class ParseError(Exception):
    pass


@dataclass
class Call:
    name: str
    line: int


@dataclass
class Skip:
    pass


@dataclass
class Return:
    pass


@dataclass
class While:
    cond: object
    body: list


@dataclass
class If:
    arms: list  # [(cond, body)] for if / else if
    orelse: list | None = None


@dataclass
class Not:
    arg: object


@dataclass
class And:
    args: list


@dataclass
class Or:
    args: list


@dataclass
class Lit:
    value: bool


@dataclass
class Pred:
    name: str
    line: int


TOKEN_RE = re.compile(
    r"""
    (?P<ws>[ \t\r\n\ufeff]+)
  | (?P<linecomment>//[^\n]*)
  | (?P<blockcomment>/\*.*?\*/)
  | (?P<annot>@(?:pre|post)\b)
  | (?P<ident>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<punct>[(){};,.])
  | (?P<hole>\?\?[A-Za-z0-9_]*)
    """,
    re.VERBOSE | re.DOTALL,
)


def tokenize(src: str):
    toks = []
    pos, line = 0, 1
    while pos < len(src):
        m = TOKEN_RE.match(src, pos)
        if not m:
            if src.startswith("/*", pos):
                raise ParseError(f"line {line}: unterminated /* comment")
            raise ParseError(f"line {line}: unexpected character {src[pos]!r}")
        kind = m.lastgroup
        text = m.group()
        if kind not in ("ws", "linecomment", "blockcomment"):
            toks.append((kind, text, line))
        line += text.count("\n")
        pos = m.end()
    toks.append(("eof", "", line))
    return toks


KEYWORDS = {"while", "if", "else", "def", "import", "return", "skip", "not", "and", "or", "true", "false"}


class Parser:
    def __init__(self, src: str):
        self.toks = tokenize(src)
        self.i = 0

    def peek(self, k=0):
        return self.toks[self.i + k]

    def next(self):
        t = self.toks[self.i]
        self.i += 1
        return t

    def at(self, text, k=0):
        t = self.peek(k)
        return t[0] in ("ident", "punct", "annot") and t[1] == text

    def expect(self, text):
        t = self.next()
        if t[1] != text or t[0] not in ("ident", "punct"):
            raise ParseError(f"line {t[2]}: expected {text!r}, found {t[1] or 'end of file'!r}")
        return t

    def ident(self):
        t = self.next()
        if t[0] != "ident" or t[1] in KEYWORDS:
            raise ParseError(f"line {t[2]}: expected a name, found {t[1] or 'end of file'!r}")
        return t

    def program(self):
        stmts = []
        while self.peek()[0] != "eof":
            if self.at("import"):
                self.next()
                self.ident()
                while self.at("."):
                    self.next()
                    self.ident()
                self.expect(";")
                continue
            if self.peek()[0] == "ident" and self.peek()[1] in ("def", "domain", "type", "object", "pred", "skill"):
                raise ParseError(f"line {self.peek()[2]}: `{self.peek()[1]}` is not supported by reference.py")
            stmts.append(self.stmt())
        return stmts

    def block(self):
        self.expect("{")
        stmts = []
        while not self.at("}"):
            if self.peek()[0] == "eof":
                raise ParseError("unexpected end of file: missing '}'")
            stmts.append(self.stmt())
        self.expect("}")
        return stmts

    def body(self):
        if self.at("{"):
            return self.block()
        return [self.stmt()]

    def stmt(self):
        while self.peek()[0] == "annot":  # @pre(c) / @post(c): parsed, ignored
            self.next()
            self.expect("(")
            self.cond()
            self.expect(")")
        t = self.peek()
        if t[0] == "hole":
            raise ParseError(f"line {t[2]}: a hole `{t[1]}` cannot run")
        if self.at("while"):
            self.next()
            self.expect("(")
            c = self.cond()
            self.expect(")")
            b = self.body()
            if self.at(";"):
                self.next()
            return While(c, b)
        if self.at("if"):
            self.next()
            self.expect("(")
            c = self.cond()
            self.expect(")")
            arms = [(c, self.body())]
            orelse = None
            while self.at("else"):
                self.next()
                if self.at("if"):
                    self.next()
                    self.expect("(")
                    c = self.cond()
                    self.expect(")")
                    arms.append((c, self.body()))
                else:
                    orelse = self.body()
                    break
            if self.at(";"):
                self.next()
            return If(arms, orelse)
        if self.at("skip"):
            self.next()
            self.expect(";")
            return Skip()
        if self.at("return"):
            self.next()
            self.expect(";")
            return Return()
        name = self.ident()
        self.expect("(")
        if not self.at(")"):
            raise ParseError(f"line {name[2]}: `{name[1]}` takes no arguments in the highway domain")
        self.expect(")")
        self.expect(";")
        if name[1] not in SKILLS:
            raise ParseError(f"line {name[2]}: unknown skill `{name[1]}` (skills: {', '.join(SKILLS)})")
        return Call(name[1], name[2])

    # cond = conj (or conj)*; conj = unary (and unary)*; unary = not* primary
    def cond(self):
        args = [self.conj()]
        while self.at("or"):
            self.next()
            args.append(self.conj())
        return args[0] if len(args) == 1 else Or(args)

    def conj(self):
        args = [self.unary()]
        while self.at("and"):
            self.next()
            args.append(self.unary())
        return args[0] if len(args) == 1 else And(args)

    def unary(self):
        if self.at("not"):
            self.next()
            return Not(self.unary())
        return self.primary()

    def primary(self):
        if self.at("("):
            self.next()
            c = self.cond()
            self.expect(")")
            return c
        if self.at("true") or self.at("false"):
            return Lit(self.next()[1] == "true")
        name = self.ident()
        self.expect("(")
        if not self.at(")"):
            raise ParseError(f"line {name[2]}: `{name[1]}` takes no arguments in the highway domain")
        self.expect(")")
        if name[1] not in PREDICATES:
            raise ParseError(f"line {name[2]}: unknown predicate `{name[1]}` (predicates: {', '.join(PREDICATES)})")
        return Pred(name[1], name[2])


def parse_program(src: str):
    return Parser(src).program()


def load_program(path: str):
    with open(path, encoding="utf-8") as f:
        return parse_program(f.read())


# ---------------------------------------------------------------------------------------------------
# Interpreter

class Stop(Exception):
    """Ends the run; `why` is one of crash, fuel, stuck, return."""

    def __init__(self, why: str):
        self.why = why


@dataclass
class Episode:
    env: object
    obs: object
    reward: float = 0.0
    skills: int = 0
    crashed: bool = False
    step_time: float = 0.0
    trace: list | None = None
    road: object = field(default=None)


def predicate(ep: Episode, name: str) -> bool:
    ego = ep.env.unwrapped.vehicle
    v = ego.speed
    ts = ego.target_speeds  # [20, 25, 30]; the artifact compares the absolute speed with them
    if v > ts[1]:
        row = 2
    elif v > ts[0]:
        row = 1
    else:
        row = 0
    col = PREDICATES[name]
    return float(ep.obs[row, col, 0:HORIZON_BINS].sum()) == 0.0


def custom_reward(env) -> float:
    """HighwayRobot.custom_reward of the artifact (Get_Start/highway_general/robot.py)."""
    from highway_env import utils
    import numpy as np

    u = env.unwrapped
    ego = u.vehicle
    if ego.crashed:
        return 0.0
    target_speed = ego.speed * np.cos(ego.heading)
    target_speed = utils.lmap(target_speed, u.config["reward_speed_range"], [0, 1])
    if target_speed <= 0.9:
        target_speed = 0
    target_lane = ego.target_lane_index[2]
    neighbours = u.road.network.all_side_lanes(ego.lane_index)
    target_lane = target_lane / max(len(neighbours) - 1, 1)
    return 1.0 if (target_lane == 1 and target_speed != 0) else 0.0


def skill(ep: Episode, name: str):
    if ep.skills >= FUEL:
        raise Stop("fuel")
    t0 = time.perf_counter()
    obs, _native, terminated, _truncated, _info = ep.env.step(SKILLS[name])
    ep.step_time += time.perf_counter() - t0
    ep.obs = obs
    ep.skills += 1
    r = custom_reward(ep.env)
    if ep.trace is not None:
        ego = ep.env.unwrapped.vehicle
        ep.trace.append({
            "skill": name,
            "r": r,
            "lane": int(ego.lane_index[2]),
            "target_lane": int(ego.target_lane_index[2]),
            "speed": float(ego.speed),
            "speed_index": int(ego.speed_index),
            "x": float(ego.position[0]),
            "y": float(ego.position[1]),
            "heading": float(ego.heading),
            "crashed": bool(ego.crashed),
        })
    if terminated:
        ep.crashed = True
        ep.reward = -1.0
        raise Stop("crash")
    ep.reward += r


def cond(ep: Episode, c) -> bool:
    if isinstance(c, Pred):
        return predicate(ep, c.name)
    if isinstance(c, Lit):
        return c.value
    if isinstance(c, Not):
        return not cond(ep, c.arg)
    if isinstance(c, And):
        return all(cond(ep, a) for a in c.args)
    if isinstance(c, Or):
        return any(cond(ep, a) for a in c.args)
    raise TypeError(c)


def run_block(ep: Episode, stmts):
    for s in stmts:
        if isinstance(s, Call):
            skill(ep, s.name)
        elif isinstance(s, While):
            while cond(ep, s.cond):
                before = ep.skills
                run_block(ep, s.body)
                if ep.skills == before:
                    raise Stop("stuck")
        elif isinstance(s, If):
            for c, body in s.arms:
                if cond(ep, c):
                    run_block(ep, body)
                    break
            else:
                if s.orelse is not None:
                    run_block(ep, s.orelse)
        elif isinstance(s, Skip):
            pass
        elif isinstance(s, Return):
            raise Stop("return")
        else:
            raise TypeError(s)


def run_episode(env, program, seed: int, trace: bool = False) -> dict:
    """One episode of `program` from `env.reset(seed=seed)`; returns the per-seed result."""
    t0 = time.perf_counter()
    obs, _ = env.reset(seed=seed)
    reset_time = time.perf_counter() - t0
    ep = Episode(env=env, obs=obs, trace=[] if trace else None)
    why = "end"
    try:
        run_block(ep, program)
    except Stop as s:
        why = s.why
    out = {"seed": seed, "reward": ep.reward, "crashed": ep.crashed, "skills": ep.skills, "stop": why}
    if trace:
        out["trace"] = ep.trace
    out["_reset_time"] = reset_time
    out["_step_time"] = ep.step_time
    return out


def export_world(env, seed: int, task: str) -> str:
    """The initial scene of `env.reset(seed=seed)` as a regusc highway world file (lane, x, speed, delta).

    Every vehicle of highway-fast-v0 starts on its lane's centre line with heading 0, the IDM cars'
    target speeds are their initial speeds and their lane-change timers follow from their positions, so
    these four numbers (printed with full precision) are the whole initial state.
    """
    from importlib.metadata import version

    env.reset(seed=seed)
    u = env.unwrapped
    lanes = u.config["lanes_count"]
    lines = [
        f"// highway-env {version('highway-env')} {ENV_ID}, env.reset(seed={seed}), task {task} "
        f"(vehicles_density {TASKS[task]}); written by bench/highway/reference.py --export-worlds",
        f"task {task}",
        f"lanes {lanes}",
        f"fuel {FUEL}",
    ]
    for i, v in enumerate(u.road.vehicles):
        lane = int(v.lane_index[2])
        x, y = float(v.position[0]), float(v.position[1])
        if y != 4.0 * lane or v.heading != 0:
            raise SystemExit(f"seed {seed}: vehicle {i} is not on its lane's centre line ({x}, {y}, {v.heading})")
        if i == 0:
            lines.append(f"ego {lane} {x!r} {float(v.speed)!r}")
        else:
            if float(v.target_speed) != float(v.speed):
                raise SystemExit(f"seed {seed}: vehicle {i} has target speed {v.target_speed} != speed {v.speed}")
            lines.append(f"vehicle {lane} {x!r} {float(v.speed)!r} {float(v.DELTA)!r}")
    return "\n".join(lines) + "\n"


def export_worlds(task: str, seeds, out_dir: str, env=None) -> dict:
    """Write seed-NNNNNN.world for each seed into out_dir; returns {file name: seed}."""
    import os

    env = env or make_env(task)
    os.makedirs(out_dir, exist_ok=True)
    names = {}
    for s in seeds:
        name = f"seed-{s:06d}.world"
        with open(os.path.join(out_dir, name), "w") as f:
            f.write(export_world(env, s, task))
        names[name] = s
    return names


def parse_seeds(s: str) -> range:
    m = re.fullmatch(r"(\d+)\.\.(\d+)", s.strip())
    if not m:
        raise argparse.ArgumentTypeError("seeds must be A..B (half-open)")
    a, b = int(m.group(1)), int(m.group(2))
    if b < a:
        raise argparse.ArgumentTypeError("seeds A..B need A <= B")
    return range(a, b)


def run_many(path_or_program, task: str, seeds, trace: bool = False, env=None, on_result=None):
    """Run a program over seeds; returns (results, stats). Timing covers the episodes only."""
    program = load_program(path_or_program) if isinstance(path_or_program, str) else path_or_program
    env = env or make_env(task)
    results = []
    t0 = time.perf_counter()
    for s in seeds:
        r = run_episode(env, program, s, trace=trace)
        results.append(r)
        if on_result:
            on_result(r)
    wall = time.perf_counter() - t0
    return results, summarize(results, wall)


def summarize(results, wall: float) -> dict:
    n = len(results)
    rewards = [r["reward"] for r in results]
    mean = sum(rewards) / n if n else float("nan")
    var = sum((x - mean) ** 2 for x in rewards) / (n - 1) if n > 1 else float("nan")
    sd = math.sqrt(var) if n > 1 else float("nan")
    crashes = sum(1 for r in results if r["crashed"])
    steps = sum(r["skills"] for r in results)
    step_time = sum(r["_step_time"] for r in results)
    reset_time = sum(r["_reset_time"] for r in results)
    stops = {}
    for r in results:
        stops[r["stop"]] = stops.get(r["stop"], 0) + 1
    return {
        "episodes": n,
        "mean_reward": mean,
        "std_reward": sd,
        "stderr_reward": sd / math.sqrt(n) if n > 1 else float("nan"),
        "crash_rate": crashes / n if n else float("nan"),
        "crashes": crashes,
        "mean_skills": steps / n if n else float("nan"),
        "wall": wall,
        "episodes_per_s": n / wall if wall > 0 else float("nan"),
        "step_time": step_time,
        "reset_time": reset_time,
        "steps": steps,
        "stops": stops,
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("program", nargs="?", help="the .regus program (not needed with --export-worlds)")
    ap.add_argument("--task", choices=sorted(TASKS), required=True)
    ap.add_argument("--seeds", type=parse_seeds, default=range(0, 300))
    ap.add_argument("--profile", action="store_true", help="time env.step and env.reset against the rest")
    ap.add_argument("--trace", action="store_true", help="add each skill's ego state to the JSON lines")
    ap.add_argument("--export-worlds", metavar="DIR",
                    help="write each seed's initial scene as a regusc world file into DIR (seed-NNNNNN.world) "
                         "and exit; `regusc eval P --env highway --task T --worlds DIR` then runs the same scenes")
    a = ap.parse_args(argv)

    if a.export_worlds:
        n = len(export_worlds(a.task, a.seeds, a.export_worlds))
        print(f"wrote {n} world files to {a.export_worlds}", file=sys.stderr)
        return 0
    if not a.program:
        ap.error("the program is required (unless --export-worlds)")

    try:
        program = load_program(a.program)
    except (ParseError, OSError) as e:
        print(f"reference.py: {a.program}: {e}", file=sys.stderr)
        return 1
    env = make_env(a.task)

    def emit(r):
        print(json.dumps({k: v for k, v in r.items() if not k.startswith("_")}), flush=True)

    _, st = run_many(program, a.task, a.seeds, trace=a.trace, env=env, on_result=emit)
    print(
        f"{a.program} [{a.task}] {st['episodes']} episodes: mean reward {st['mean_reward']:.4f} "
        f"± {st['stderr_reward']:.4f} (s.e.), crash rate {st['crash_rate']:.4f}, "
        f"mean skills {st['mean_skills']:.2f}, {st['episodes_per_s']:.2f} episodes/s "
        f"(stops: {st['stops']})",
        file=sys.stderr,
    )
    if a.profile:
        other = st["wall"] - st["step_time"] - st["reset_time"]
        print(
            f"profile: wall {st['wall']:.3f} s; env.step {st['step_time']:.3f} s "
            f"({100 * st['step_time'] / st['wall']:.1f}%, {1e3 * st['step_time'] / max(st['steps'], 1):.3f} ms/step "
            f"over {st['steps']} steps); env.reset {st['reset_time']:.3f} s "
            f"({100 * st['reset_time'] / st['wall']:.1f}%, {1e3 * st['reset_time'] / max(st['episodes'], 1):.3f} ms/reset); "
            f"program (predicates, reward, interpreter) {other:.3f} s ({100 * other / st['wall']:.1f}%)",
            file=sys.stderr,
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
