#!/usr/bin/env python3
"""Dev-only MuJoCo reference for the ReGuS Fetch pick-and-place domain.

Runs a ReGuS program (by default the artifact's synthesized pick-and-place program)
on gymnasium-robotics' MuJoCo `FetchPickAndPlace-v4`, with the artifact's reset
sampling, predicates, P-controller skills, slip, sticky reward and fuel
(see docs in `NOTES.md` beside this file). Never a runtime or CI dependency of regusc.

    .venv-bench/bin/python bench/fetch/reference.py --seeds 0..300 --slip 0.2 \
        --out bench/fetch/runs/mujoco-slip0.2.json
"""
from __future__ import annotations

import argparse
import json
import math
import os
import re
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")  # no rendering is done; keeps glfw quiet

import numpy as np  # noqa: E402
import gymnasium as gym  # noqa: E402
import gymnasium_robotics  # noqa: E402
import mujoco  # noqa: E402

HERE = Path(__file__).resolve().parent

PICK_AND_PLACE = """
WHILE(not(block_at_goal)) {
  IF(block_below_gripper) {
    IF(gripper_are_open) {
      IF(block_inside_gripper) { close_gripper } ELSE { move_down }
    } ELSE {
      IF(block_inside_gripper) { move_to_goal } ELSE { open_gripper }
    }
  } ELSE { move_to_block }
  idle
}
"""

ENV_ID = "FetchPickAndPlace-v4"

# ---------------------------------------------------------------------------
# Artifact constants (reskill/rl/envs/fetch_pick_and_place.py, programskill/dsl.py)
# ---------------------------------------------------------------------------
OBJ_RANGE = 0.15          # object xy = grip xy + U(-0.15, 0.15)^2 - 0.05
OBJ_SHIFT = 0.05
OBJ_MIN_DIST_GRIP = 0.1   # resample until >= 0.1 from the initial grip xy
OBJ_MIN_DIST_GOAL = 0.05  # ... and >= 0.05 from the goal xy
OBJ_Z = 0.425
TARGET_RANGE = 0.15       # goal = grip xyz + U(-0.15, 0.15)^3, z := table height
AIR_PROB = 0.5            # w.p. 0.5: z += U(0, 0.25)
AIR_MAX = 0.25
REL_GRASP = np.array([0.0, 0.0, -0.02])  # r
AT_GOAL_DIST = 0.03
INSIDE_TOL = 1e-3
BELOW_TOL = 7e-4
ABOVE_TOL = 1e-3
FINGER_THRESHOLD = 0.026
FINGER_ATOL = 1e-3
HOVER = 0.1               # workspace height of move_to_block
GAIN = 10.0
DEFAULT_FUEL = 200

SKILLS = ("move_to_block", "move_down", "move_to_goal", "open_gripper", "close_gripper", "idle")
PREDICATES = (
    "block_at_goal",
    "block_is_grasped",
    "block_above_goal",
    "block_inside_gripper",
    "block_below_gripper",
    "gripper_are_open",
)


# ---------------------------------------------------------------------------
# A tiny parser for the ReGuS program text
# ---------------------------------------------------------------------------
TOKEN = re.compile(r"\s*(WHILE|IF|ELSE|not|[A-Za-z_][A-Za-z_0-9]*|[(){};])")


def tokenize(text: str) -> list[str]:
    out, pos = [], 0
    text = text.strip()
    while pos < len(text):
        m = TOKEN.match(text, pos)
        if not m:
            if text[pos:].strip() == "":
                break
            raise SyntaxError(f"bad program text at {text[pos:pos + 20]!r}")
        out.append(m.group(1))
        pos = m.end()
    return out


# regusc's names for the artifact's (stdlib/fetch.regus), so that `--program` also takes a program
# that regusc printed (comments, `import`, `@pre`/`@post` lines are dropped).
REGUS_NAMES = {
    "atGoal": "block_at_goal",
    "grasped": "block_is_grasped",
    "aboveGoal": "block_above_goal",
    "inGripper": "block_inside_gripper",
    "belowGripper": "block_below_gripper",
    "gripperOpen": "gripper_are_open",
    "moveAbove": "move_to_block",
    "moveDown": "move_down",
    "moveToGoal": "move_to_goal",
    "openGripper": "open_gripper",
    "closeGripper": "close_gripper",
    "idle": "idle",
}


def from_regus(text: str) -> str:
    """A pick-and-place program in regusc's syntax, in the artifact's (the block as the one object)."""
    lines = [ln.split("//")[0] for ln in text.splitlines()]
    lines = [ln for ln in lines if not re.match(r"\s*(@pre|@post|import\b)", ln)]
    out = "\n".join(lines)
    if re.search(r"\b(and|or)\b", out):
        raise SyntaxError("only single (possibly negated) predicates are supported")

    def call(m):
        name, arg = m.group(1), m.group(2).strip()
        if name not in REGUS_NAMES or arg not in ("", "block"):
            raise SyntaxError(f"not a pick-and-place call: {m.group(0)}")
        return REGUS_NAMES[name]

    out = re.sub(r"\b([A-Za-z_][A-Za-z_0-9]*)\s*\(([^()]*)\)", call, out)
    out = re.sub(r"\bnot\s+([a-z_]+)", r"not(\1)", out)
    for k in ("while", "if", "else"):
        out = re.sub(rf"\b{k}\b", k.upper(), out)
    return out


class Parser:
    """stmts := stmt* ; stmt := WHILE(cond){stmts} | IF(cond){stmts} [ELSE{stmts}] | skill"""

    def __init__(self, text: str):
        self.toks = [t for t in tokenize(text) if t != ";"]
        self.i = 0

    def peek(self):
        return self.toks[self.i] if self.i < len(self.toks) else None

    def eat(self, tok=None):
        t = self.peek()
        if t is None or (tok is not None and t != tok):
            raise SyntaxError(f"expected {tok!r}, got {t!r}")
        self.i += 1
        return t

    def cond(self):
        self.eat("(")
        if self.peek() == "not":
            self.eat("not")
            self.eat("(")
            name = self.eat()
            self.eat(")")
            neg = True
        else:
            name, neg = self.eat(), False
        self.eat(")")
        if name not in PREDICATES and name != "gripper_are_closed":
            raise SyntaxError(f"unknown predicate {name}")
        return (name, neg)

    def block(self):
        self.eat("{")
        body = self.stmts()
        self.eat("}")
        return body

    def stmts(self):
        out = []
        while self.peek() not in (None, "}"):
            t = self.eat()
            if t == "WHILE":
                c = self.cond()
                out.append(("while", c, self.block()))
            elif t == "IF":
                c = self.cond()
                then = self.block()
                other = None
                if self.peek() == "ELSE":
                    self.eat("ELSE")
                    other = self.block()
                out.append(("if", c, then, other))
            elif t in SKILLS:
                out.append(("skill", t))
            else:
                raise SyntaxError(f"unknown statement {t}")
        return out

    def program(self):
        p = self.stmts()
        if self.peek() is not None:
            raise SyntaxError(f"trailing {self.peek()!r}")
        return p


# ---------------------------------------------------------------------------
# The environment: gymnasium-robotics Fetch with the artifact's reset and DSL
# ---------------------------------------------------------------------------
class FetchDomain:
    def __init__(self):
        gym.register_envs(gymnasium_robotics)
        self.env = gym.make(ENV_ID).unwrapped  # no TimeLimit (50) and no checker
        self.model = self.env.model
        self.data = self.env.data
        self.env.reset(seed=0)
        self.initial_gripper_xpos = self.env.initial_gripper_xpos.copy()
        self.height_offset = float(self.env.height_offset)
        self.mocap_id = 0

    # -- reset ---------------------------------------------------------------
    def sample(self, rng: np.random.Generator):
        """Artifact order: goal first (3 uniforms, 1 uniform, maybe 1 more), then the
        object xy by rejection (2 uniforms per try)."""
        g0 = self.initial_gripper_xpos
        goal = g0 + rng.uniform(-TARGET_RANGE, TARGET_RANGE, size=3)
        goal[2] = self.height_offset
        in_air = bool(rng.uniform() < AIR_PROB)
        if in_air:
            goal[2] += rng.uniform(0.0, AIR_MAX)
        obj = g0[:2].copy()
        while (np.linalg.norm(obj - g0[:2]) < OBJ_MIN_DIST_GRIP
               or np.linalg.norm(obj - goal[:2]) < OBJ_MIN_DIST_GOAL):
            obj = g0[:2] + rng.uniform(-OBJ_RANGE, OBJ_RANGE, size=2) - OBJ_SHIFT
        return goal, obj, in_air

    def reset(self, seed: int):
        rng = np.random.default_rng(seed)
        goal, obj, in_air = self.sample(rng)
        env = self.env
        env.reset(seed=seed)  # restores the post-setup state (its own object/goal draw is overwritten)
        qadr = self.model.jnt_qposadr[mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, "object0:joint")]
        self.data.qpos[qadr:qadr + 2] = obj
        self.data.qpos[qadr + 2] = OBJ_Z
        env.goal = goal.copy()
        mujoco.mj_forward(self.model, self.data)
        self.obs = env._get_obs()
        self._cache()
        return rng, goal, obj, in_air

    def _cache(self):
        o = self.obs["observation"]
        # gymnasium-robotics layout: grip 0:3, block 3:6, rel 6:9, fingers 9:11 (r, l) ...
        # the artifact's layout is grip 0:3, fingers 3:5, ..., block 10:13; same quantities.
        self.grip = o[0:3]
        self.block = o[3:6]
        self.fingers = o[9:11]
        self.goal = self.obs["desired_goal"]

    def step(self, action):
        self.obs, _, _, _, _ = self.env.step(np.asarray(action, dtype=np.float64))
        self._cache()

    # -- predicates (artifact §3.2) -------------------------------------------
    def block_at_goal(self):
        return float(np.linalg.norm(self.block - self.goal)) < AT_GOAL_DIST

    def block_inside_gripper(self):
        d = (self.grip - self.block) - REL_GRASP
        return float(np.sum(d * d)) < INSIDE_TOL

    def gripper_are_closed(self):
        f0 = float(self.fingers[0])
        return abs(f0 - FINGER_THRESHOLD) < FINGER_ATOL or f0 - FINGER_THRESHOLD < 0

    def gripper_are_open(self):
        return float(self.fingers[0]) > FINGER_THRESHOLD + FINGER_ATOL

    def block_is_grasped(self):
        return self.block_inside_gripper() and self.gripper_are_closed()

    def block_below_gripper(self):
        dx, dy = self.grip[0] - self.block[0], self.grip[1] - self.block[1]
        return dx * dx + dy * dy < BELOW_TOL

    def block_above_goal(self):
        t = self.goal + REL_GRASP + np.array([0.0, 0.0, HOVER])
        d = self.block - t
        return float(np.sum(d * d)) < ABOVE_TOL

    def pred(self, name):
        return bool(getattr(self, name)())

    def abstract_state(self):
        return {p: self.pred(p) for p in PREDICATES}

    # -- skills (artifact §3.3): the 4-D action of one env step -----------------
    def move_action(self, target, grip_cmd):
        a = GAIN * (np.asarray(target) - self.grip)
        return np.array([a[0], a[1], a[2], grip_cmd])

    def skill_action(self, name):
        if name == "move_to_block":
            return self.move_action(self.block + REL_GRASP + np.array([0, 0, HOVER]), 0.0)
        if name == "move_down":
            t = self.block + REL_GRASP
            t[0], t[1] = self.grip[0], self.grip[1]
            return self.move_action(t, 0.0 if self.gripper_are_open() else -1.0)
        if name == "move_to_goal":
            # goal + r + (0, 0, 0.02): the offsets cancel
            return self.move_action(self.goal + REL_GRASP + np.array([0, 0, 0.02]), -1.0)
        if name == "open_gripper":
            return np.array([0.0, 0.0, 0.0, 1.0])
        if name == "close_gripper":
            return np.array([0.0, 0.0, 0.0, -1.0])
        raise ValueError(name)


# ---------------------------------------------------------------------------
# ReGuS tree-walker: fuel checked before each skill and each loop iteration
# ---------------------------------------------------------------------------
class Episode:
    def __init__(self, dom: FetchDomain, seed: int, slip: float, fuel: int, trace: bool,
                 artifact_fuel: bool = False):
        self.dom, self.seed, self.slip, self.fuel = dom, seed, slip, fuel
        # regusc/brief: a skill runs while steps < fuel (at most `fuel` skills).
        # The artifact's SkillRobot.no_fuel() is `max_steps < _elapsed_steps`, so it runs
        # while steps <= fuel: at most fuel + 1 skills. --artifact-fuel selects that.
        self.artifact_fuel = artifact_fuel
        self.rng, goal, obj, in_air = dom.reset(seed)
        self.steps = 0          # fuel used (skills incl. idle)
        self.sim_steps = 0      # env steps (skills other than idle)
        self.reward = 0.0       # sticky: 1 at goal, 0.5 once grasped
        self.grasped_ever = False
        self.holding = False    # grasped at some point and block still inside the gripper
        self.drops = 0
        self.drops_after_slip = 0   # the block left the gripper after a slip, not regrasped in between
        self.drops_unforced = 0     # ... with no slip since the last grasp (slid out / released by a4=0)
        self.slip_since_grasp = False
        self.slips = 0          # slip fired (block was grasped and the draw hit)
        self.slip_events = []   # what happened after each slip
        self.pending_slip = None
        self.first_grasp_offset = None  # block - grip at the first grasped step
        self.trailing_close = 0  # physical skills in a row at the end that were close_gripper
        self.sim_time = 0.0
        self.trace = [] if trace else None
        self.init = {"goal": goal.tolist(), "block_xy": obj.tolist(), "goal_in_air": in_air}
        if trace:
            self.trace.append(self.snapshot(None, None, False))

    def no_fuel(self):
        return self.steps > self.fuel if self.artifact_fuel else self.steps >= self.fuel

    def cond(self, c):
        name, neg = c
        v = self.dom.pred(name)
        return (not v) if neg else v

    def snapshot(self, skill, action, slipped):
        d = self.dom
        return {
            "t": self.steps,
            "skill": skill,
            "action": None if action is None else [round(float(x), 6) for x in action],
            "slip": slipped,
            "grip": [round(float(x), 6) for x in d.grip],
            "block": [round(float(x), 6) for x in d.block],
            "fingers": [round(float(x), 6) for x in d.fingers],
            "mocap": [round(float(x), 6) for x in d.data.mocap_pos[0]],
            "pred": {**d.abstract_state(), "gripper_are_closed": d.pred("gripper_are_closed")},
            "reward": self.reward,
        }

    def run_skill(self, name):
        if self.no_fuel():
            return
        d = self.dom
        # one uniform per skill call, as the artifact draws np.random.rand() per call
        u = self.rng.uniform()
        grasped = d.block_is_grasped()
        slipped = False
        action = None
        if name != "idle":
            action = d.skill_action(name)
            if grasped and u < self.slip:
                action[3] = 1.0
                slipped = True
                self.slips += 1
            t0 = time.perf_counter()
            d.step(action)
            self.sim_time += time.perf_counter() - t0
            self.sim_steps += 1
            self.trailing_close = self.trailing_close + 1 if name == "close_gripper" else 0
        self.steps += 1
        # bookkeeping
        inside = d.pred("block_inside_gripper")
        grasped_now = d.pred("block_is_grasped")
        if self.pending_slip is not None and not slipped:
            ev = self.slip_events[self.pending_slip]
            if not inside:
                ev["outcome"], ev["resolved_after_steps"] = "lost", self.steps - ev["t"]
                self.pending_slip = None
            elif grasped_now:
                ev["outcome"], ev["resolved_after_steps"] = "regrasped", self.steps - ev["t"]
                self.pending_slip = None
        if grasped_now:
            if not self.grasped_ever:
                self.first_grasp_offset = [round(float(x), 6) for x in d.block - d.grip]
            self.grasped_ever = True
            self.holding = True
            self.slip_since_grasp = False
        if slipped:
            self.slip_since_grasp = True
        if self.holding and not inside:
            self.holding = False
            if not d.block_at_goal():
                self.drops += 1
                if self.slip_since_grasp:
                    self.drops_after_slip += 1
                else:
                    self.drops_unforced += 1
        if slipped:
            if self.pending_slip is not None:  # a second slip before the first resolved
                self.slip_events[self.pending_slip]["outcome"] = "superseded"
                self.pending_slip = None
            ev = {
                "t": self.steps,
                "skill": name,
                "finger0_after": round(float(d.fingers[0]), 6),
                "inside_after": inside,
                "grasped_after": grasped_now,
                "block_minus_grip_after": [round(float(x), 6) for x in d.block - d.grip],
                "outcome": None,
            }
            if not inside:
                ev["outcome"], ev["resolved_after_steps"] = "lost", 0
            else:
                self.pending_slip = len(self.slip_events)
            self.slip_events.append(ev)
        # sticky reward
        if d.block_at_goal():
            self.reward = 1.0
        elif d.block_is_grasped() and self.reward == 0.0:
            self.reward = 0.5
        if self.trace is not None:
            self.trace.append(self.snapshot(name, action, slipped))

    def run_stmts(self, stmts):
        for s in stmts:
            if self.no_fuel():
                return
            kind = s[0]
            if kind == "skill":
                self.run_skill(s[1])
            elif kind == "if":
                _, c, then, other = s
                if self.cond(c):
                    self.run_stmts(then)
                elif other is not None:
                    self.run_stmts(other)
            elif kind == "while":
                _, c, body = s
                while not self.no_fuel() and self.cond(c):
                    self.run_stmts(body)

    def record(self):
        d = self.dom
        body = mujoco.mj_name2id(d.model, mujoco.mjtObj.mjOBJ_BODY, "object0")
        return {
            "seed": self.seed,
            "reward": self.reward,
            "success": bool(self.reward == 1.0),
            "steps": self.steps,
            "sim_steps": self.sim_steps,
            "grasped_ever": bool(self.grasped_ever),
            "drops": self.drops,
            "drops_after_slip": self.drops_after_slip,
            "drops_unforced": self.drops_unforced,
            "first_grasp_offset": self.first_grasp_offset,
            "slips": self.slips,
            "goal_in_air": self.init["goal_in_air"],
            # How the episode ended: the block's final pose (w, x, y, z) and the fingers, and how
            # many of the last physical skills were `close_gripper` (a long run: the fingers
            # close on the block and never reach "closed").
            "final_block": [round(float(x), 6) for x in d.block],
            "final_block_quat": [round(float(x), 6) for x in d.data.xquat[body]],
            "final_fingers": [round(float(x), 6) for x in d.fingers],
            "trailing_close": self.trailing_close,
        }


def parse_seeds(s: str):
    if ".." in s:
        a, b = s.split("..")
        return list(range(int(a), int(b)))
    return [int(x) for x in s.split(",")]


def wilson(k, n, z=1.96):
    if n == 0:
        return (0.0, 0.0)
    p = k / n
    den = 1 + z * z / n
    c = (p + z * z / (2 * n)) / den
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return (c - h, c + h)


def versions():
    import importlib.metadata as md
    return {p: md.version(p) for p in ("gymnasium-robotics", "gymnasium", "mujoco", "numpy")}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", default="0..300", help="A..B (B exclusive) or a,b,c")
    ap.add_argument("--slip", type=float, default=0.2)
    ap.add_argument("--fuel", type=int, default=DEFAULT_FUEL)
    ap.add_argument("--artifact-fuel", action="store_true",
                    help="the artifact's off-by-one: skills run while steps <= fuel (fuel+1 skills)")
    ap.add_argument("--program", type=Path, help="ReGuS program text (default: the artifact's pick.txt program)")
    ap.add_argument("--out", type=Path, help="results JSON")
    ap.add_argument("--trace", default="", help="seeds to trace, e.g. 0,1,2")
    ap.add_argument("--trace-dir", type=Path, default=HERE / "runs")
    args = ap.parse_args(argv)

    text = args.program.read_text() if args.program else PICK_AND_PLACE
    if re.search(r"^\s*import\s+fetch\b", text, re.M):
        text = from_regus(text)
    prog = Parser(text).program()
    seeds = parse_seeds(args.seeds)
    trace_seeds = set(parse_seeds(args.trace)) if args.trace else set()

    dom = FetchDomain()
    records, slip_events = [], []
    sim_time = 0.0
    c0 = time.process_time()
    t0 = time.perf_counter()
    for seed in seeds:
        ep = Episode(dom, seed, args.slip, args.fuel, seed in trace_seeds, args.artifact_fuel)
        ep.run_stmts(prog)
        rec = ep.record()
        records.append(rec)
        slip_events.extend({"seed": seed, **e} for e in ep.slip_events)
        sim_time += ep.sim_time
        if ep.trace is not None:
            args.trace_dir.mkdir(parents=True, exist_ok=True)
            (args.trace_dir / f"trace-seed{seed}.json").write_text(json.dumps({
                "seed": seed, "slip": args.slip, "fuel": args.fuel, "init": ep.init,
                "record": rec, "trace": ep.trace}, indent=1))
    wall = time.perf_counter() - t0
    cpu = time.process_time() - c0

    n = len(records)
    k = sum(r["success"] for r in records)
    lo, hi = wilson(k, n)
    total_sim = sum(r["sim_steps"] for r in records)
    steps = [r["steps"] for r in records]
    succ_steps = [r["steps"] for r in records if r["success"]]
    ev = slip_events
    summary = {
        "env": ENV_ID,
        "versions": versions(),
        "n": n,
        "slip": args.slip,
        "fuel": args.fuel,
        "fuel_rule": "steps <= fuel (artifact)" if args.artifact_fuel else "steps < fuel",
        "successes": k,
        "success_rate": k / n if n else 0.0,
        "wilson95": [lo, hi],
        "mean_reward": float(np.mean([r["reward"] for r in records])) if n else 0.0,
        "mean_steps": float(np.mean(steps)) if n else 0.0,
        "median_steps": float(np.median(steps)) if n else 0.0,
        "mean_steps_success": float(np.mean(succ_steps)) if succ_steps else None,
        "steps_percentiles_5_25_50_75_95": [float(x) for x in np.percentile(steps, [5, 25, 50, 75, 95])] if n else [],
        "steps_histogram_bins20": np.histogram(steps, bins=range(0, args.fuel + 21, 20))[0].tolist() if n else [],
        "grasped_ever_rate": float(np.mean([r["grasped_ever"] for r in records])) if n else 0.0,
        "drops_per_episode": float(np.mean([r["drops"] for r in records])) if n else 0.0,
        "slips_per_episode": float(np.mean([r["slips"] for r in records])) if n else 0.0,
        "slip_events": len(ev),
        "slip_then_not_grasped": sum(not e["grasped_after"] for e in ev),
        "slip_then_not_inside": sum(not e["inside_after"] for e in ev),
        "slip_outcomes": {o: sum(e["outcome"] == o for e in ev) for o in ("lost", "regrasped", "superseded", None)},
        "slip_lost_after_steps_hist": {str(k): sum(e["outcome"] == "lost" and e.get("resolved_after_steps") == k for e in ev)
                                       for k in range(0, 6)},
        "drops_after_slip_per_episode": float(np.mean([r["drops_after_slip"] for r in records])) if n else 0.0,
        "drops_unforced_total": sum(r["drops_unforced"] for r in records),
        "first_grasp_abs_dx_mm_p50_p95_max": [float(np.percentile(gx, q)) for q in (50, 95, 100)] if (gx := [abs(r["first_grasp_offset"][0]) * 1e3 for r in records if r["first_grasp_offset"]]) else None,
        "first_grasp_abs_dy_mm_p50_p95_max": [float(np.percentile(gy, q)) for q in (50, 95, 100)] if (gy := [abs(r["first_grasp_offset"][1]) * 1e3 for r in records if r["first_grasp_offset"]]) else None,
        "first_grasp_dz_mm_p5_p50_p95": [float(np.percentile(gz, q)) for q in (5, 50, 95)] if (gz := [r["first_grasp_offset"][2] * 1e3 for r in records if r["first_grasp_offset"]]) else None,
        "failures_in_air": sum((not r["success"]) and r["goal_in_air"] for r in records),
        "failures_on_table": sum((not r["success"]) and not r["goal_in_air"] for r in records),
        "sim_steps_total": total_sim,
        "wall_s": wall,
        "skill_steps_per_s": total_sim / wall if wall > 0 else None,
        "cpu_s": cpu,
        "skill_steps_per_cpu_s": total_sim / cpu if cpu > 0 else None,  # less sensitive to machine load
        "load_avg_1min_at_end": os.getloadavg()[0],
        "env_step_only_per_s": total_sim / sim_time if sim_time > 0 else None,
    }
    summary["slip_outcomes"] = {str(k): v for k, v in summary["slip_outcomes"].items()}
    out = {"summary": summary, "records": records, "slip_events": slip_events}
    s = summary
    print(f"{ENV_ID} slip={args.slip} n={n}: success {k}/{n} = {s['success_rate']:.3f} "
          f"[{lo:.3f}, {hi:.3f}], mean reward {s['mean_reward']:.3f}, mean steps {s['mean_steps']:.1f}, "
          f"drops/ep {s['drops_per_episode']:.3f}, {s['skill_steps_per_s']:.0f} skill steps/s "
          f"(env.step alone {s['env_step_only_per_s']:.0f}/s; {s['skill_steps_per_cpu_s']:.0f} per CPU-s, "
          f"load {s['load_avg_1min_at_end']:.1f})")
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(out, indent=1))
    return out


if __name__ == "__main__":
    main()
