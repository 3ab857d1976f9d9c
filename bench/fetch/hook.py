#!/usr/bin/env python3
"""Dev-only MuJoCo reference for the ReGuS Fetch *Hook* task (lower priority than reference.py).

gymnasium-robotics has no hook env. This script builds the scene itself with `mujoco.MjSpec` on
top of gymnasium-robotics' own Fetch model (`fetch/pick_and_place.xml`: the same robot, block
and actuators), changing what the artifact's hook scene changes: a bigger table at
(1.65, 0.75, 0.2) with half-size (0.5, 0.45, 0.2), and an L-shaped free "hook" of two 2 kg boxes
(shaft half (0.4, 0.015, 0.015); head half (0.015, 0.1, 0.015) at (0.4, 0.085, 0) in the hook frame;
the observed "hook" point at (-0.25, 0, 0)). These numbers are those of the public FetchHook scene
the artifact's FetchHookOptimized-v0 derives from (same initial qpos, goal and block sampling); the
artifact's own hook.xml is not available, so this is a reconstruction, not the artifact's file.

The env loop (setup, 20 substeps per step, mocap + finger control) uses gymnasium-robotics'
`mujoco_utils` helpers, so it behaves as its Fetch envs do.

Runs the artifact's synthesized hook program with the hand-written `pick_up_hook` library procedure:

    WHILE(not(block_at_goal)) { IF(hook_grasped) { IF(hook_aligned) { sweep } ELSE { align } }
                                ELSE { pick_up_hook } idle }

    .venv-bench/bin/python bench/fetch/hook.py --seeds 0..100 --out bench/fetch/runs/mujoco-hook.json
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402
import mujoco  # noqa: E402
import gymnasium_robotics  # noqa: E402
from gymnasium_robotics.utils import mujoco_utils as mu  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from reference import tokenize, wilson, versions  # noqa: E402,F401

HERE = Path(__file__).resolve().parent

HOOK_PROGRAM = """
WHILE(not(block_at_goal)) {
  IF(hook_grasped) { IF(hook_aligned) { sweep } ELSE { align } } ELSE { pick_up_hook }
  idle
}
"""
# the artifact's pick_and_place() procedure in robot_hook_dsl.py, retargeted to the hook
PICK_UP_HOOK = """
WHILE(not(object_at_target)) {
  IF(object_below_gripper) {
    IF(gripper_are_open) {
      IF(object_inside_gripper) { close_gripper } ELSE { move_down }
    } ELSE {
      IF(object_is_grasped) { move_to_target } ELSE { open_gripper }
    }
  } ELSE { move_to_object }
  idle
}
"""

GOAL = np.array([1.65, 0.75, 0.42])
INITIAL_QPOS = {
    "robot0:slide0": 0.405,
    "robot0:slide1": 0.48,
    "robot0:slide2": 0.0,
    "object0:joint": [1.25, 0.53, 0.4, 1.0, 0.0, 0.0, 0.0],
    "hook:joint": [1.35, 0.35, 0.4, 1.0, 0.0, 0.0, 0.0],
}
N_SUBSTEPS = 20
GRIPPER_EXTRA_HEIGHT = 0.2
SKILLS = ("align", "sweep", "idle", "move_to_object", "open_gripper", "close_gripper",
          "move_down", "move_to_target")
PREDICATES = ("block_at_goal", "hook_grasped", "hook_aligned", "object_at_target",
              "object_below_gripper", "object_inside_gripper", "object_is_grasped", "gripper_are_open")
PROCEDURES = ("pick_up_hook",)


def build_model():
    xml = Path(gymnasium_robotics.__file__).parent / "envs" / "assets" / "fetch" / "pick_and_place.xml"
    spec = mujoco.MjSpec.from_file(str(xml))
    table = spec.body("table0")
    table.pos = [1.65, 0.75, 0.2]
    table.geoms[0].size = [0.5, 0.45, 0.2]
    hook = spec.worldbody.add_body(name="hook", pos=[1.0, 0.025, 0.025])
    hook.add_joint(name="hook:joint", type=mujoco.mjtJoint.mjJNT_FREE, damping=0.01)
    box = mujoco.mjtGeom.mjGEOM_BOX
    hook.add_geom(name="hook_base", type=box, size=[0.4, 0.015, 0.015], condim=3, mass=2.0)
    hook.add_geom(name="hook_head", type=box, size=[0.015, 0.1, 0.015], pos=[0.4, 0.085, 0.0],
                  condim=3, mass=2.0)
    hook.add_site(name="hook", pos=[-0.25, 0.0, 0.0], size=[0.002, 0.002, 0.002])
    return spec.compile()


class HookDomain:
    def __init__(self):
        self.model = build_model()
        self.data = mujoco.MjData(self.model)
        m, d = self.model, self.data
        for name, value in INITIAL_QPOS.items():
            mu.set_joint_qpos(m, d, name, value)
        mu.reset_mocap_welds(m, d)
        mujoco.mj_forward(m, d)
        target = np.array([-0.498, 0.005, -0.431 + GRIPPER_EXTRA_HEIGHT]) + mu.get_site_xpos(m, d, "robot0:grip")
        mu.set_mocap_pos(m, d, "robot0:mocap", target)
        mu.set_mocap_quat(m, d, "robot0:mocap", np.array([1.0, 0.0, 1.0, 0.0]))
        for _ in range(10):
            mujoco.mj_step(m, d, nstep=N_SUBSTEPS)
        self.initial_gripper_xpos = mu.get_site_xpos(m, d, "robot0:grip").copy()
        self.initial_qpos = d.qpos.copy()
        self.initial_qvel = d.qvel.copy()
        self.initial_time = d.time
        self.obj_adr = m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "object0:joint")]
        self.r_adr = m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "robot0:r_gripper_finger_joint")]
        self.l_adr = m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "robot0:l_gripper_finger_joint")]
        self.sites = {n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, n) for n in ("robot0:grip", "object0", "hook")}
        self.hook_body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "hook")
        self.goal = GOAL.copy()

    def reset(self, seed):
        """The artifact's order: one throw-away uniform, then block x = 1.8 + U(-0.05, 0.10),
        y = 0.75 + U(-0.05, 0.05) until >= 0.1 from the goal in xy."""
        rng = np.random.default_rng(seed)
        m, d = self.model, self.data
        rng.uniform(-0.05, 0.05)
        while True:
            x = 1.8 + rng.uniform(-0.05, 0.10)
            y = 0.75 + rng.uniform(-0.05, 0.05)
            if (x - GOAL[0]) ** 2 + (y - GOAL[1]) ** 2 >= 0.01:
                break
        mujoco.mj_resetData(m, d)
        d.time = self.initial_time
        d.qpos[:] = self.initial_qpos
        d.qvel[:] = self.initial_qvel
        d.qpos[self.obj_adr:self.obj_adr + 2] = (x, y)
        mujoco.mj_forward(m, d)
        self._cache()
        return rng, np.array([x, y])

    def _cache(self):
        d = self.data
        self.grip = d.site_xpos[self.sites["robot0:grip"]].copy()
        self.block = d.site_xpos[self.sites["object0"]].copy()
        self.hook = d.site_xpos[self.sites["hook"]].copy()
        self.hook_quat = d.xquat[self.hook_body].copy()
        self.fingers = np.array([d.qpos[self.r_adr], d.qpos[self.l_adr]])

    def step(self, action):
        a = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
        full = np.concatenate([a[:3] * 0.05, [1.0, 0.0, 1.0, 0.0], [a[3], a[3]]])
        mu.ctrl_set_action(self.model, self.data, full)
        mu.mocap_set_action(self.model, self.data, full)
        mujoco.mj_step(self.model, self.data, nstep=N_SUBSTEPS)
        self._cache()

    # -- predicates (artifact fetch_hook.py) ----------------------------------
    def _closed(self, threshold, atol):
        f0 = self.fingers[0]
        return abs(f0 - threshold) < atol or f0 - threshold < 0

    def _inside(self, target, rel, atol):
        d = (self.grip - target) - np.asarray(rel)
        return float(np.sum(d * d)) < atol

    def block_at_goal(self):
        return float(np.linalg.norm(self.block - self.goal)) < 0.03

    def env_success(self):  # the env's sparse reward / test_program criterion
        return float(np.linalg.norm(self.block - self.goal)) <= 0.05

    def hook_grasped(self):
        return self._inside(self.hook, (0, 0, -0.05), 1e-2) and self._closed(0.024, 1e-2)

    def hook_aligned(self):
        tx, ty = self.block[0] - 0.5, self.block[1] - 0.05
        return self.hook[0] < tx + 0.1 and self.hook[1] + 0.1 > ty

    def object_at_target(self):
        return abs(self.hook[2] - 0.5) <= 0.05

    def object_below_gripper(self):
        dx, dy = self.grip[0] - self.hook[0], self.grip[1] - self.hook[1]
        return dx * dx + dy * dy < 1e-3

    def object_inside_gripper(self):
        return self._inside(self.hook, (0, 0, -0.02), 1e-3)

    def object_is_grasped(self):
        return self.object_inside_gripper() and self._closed(0.024, 1e-3)

    def gripper_are_open(self):
        return self.fingers[0] > 0.024 + 1e-3

    def pred(self, name):
        return bool(getattr(self, name)())

    # -- skills (artifact hook_dsl.py) ----------------------------------------
    def _move(self, target, a4):
        a = 10.0 * (np.asarray(target) - self.grip)
        return np.array([a[0], a[1], a[2], a4])

    def skill_action(self, name):
        if name == "align":
            return self._move([self.block[0] - 0.5, self.block[1] - 0.05, 0.45], -1.0)
        if name == "sweep":
            dvec = (self.goal - self.block)[:2]
            dvec = dvec / np.linalg.norm(dvec)
            return np.array([3.0 * dvec[0], 3.0 * dvec[1], 0.0, -1.0])
        if name == "move_to_object":
            return self._move(self.hook + np.array([0.0, 0.0, -0.02 + 0.1]), 0.0)
        if name == "move_down":
            return self._move(self.hook + np.array([0.0, 0.0, -0.05]), 0.0)
        if name == "move_to_target":
            return self._move([self.hook[0], self.hook[1], 0.5], -1.0)
        if name == "open_gripper":
            return np.array([0.0, 0.0, 0.0, 1.0])
        if name == "close_gripper":
            return np.array([0.0, 0.0, 0.0, -1.0])
        raise ValueError(name)


def parse(text):
    """Same syntax as reference.Parser, with this domain's names."""
    toks = [t for t in tokenize(text) if t != ";"]
    pos = [0]

    def peek():
        return toks[pos[0]] if pos[0] < len(toks) else None

    def eat(t=None):
        x = peek()
        if x is None or (t is not None and x != t):
            raise SyntaxError(f"expected {t!r}, got {x!r}")
        pos[0] += 1
        return x

    def cond():
        eat("(")
        neg = False
        if peek() == "not":
            eat("not"); eat("("); name = eat(); eat(")"); neg = True
        else:
            name = eat()
        eat(")")
        if name not in PREDICATES:
            raise SyntaxError(name)
        return (name, neg)

    def block():
        eat("{"); b = stmts(); eat("}")
        return b

    def stmts():
        out = []
        while peek() not in (None, "}"):
            t = eat()
            if t == "WHILE":
                c = cond(); out.append(("while", c, block()))
            elif t == "IF":
                c = cond(); th = block(); el = None
                if peek() == "ELSE":
                    eat("ELSE"); el = block()
                out.append(("if", c, th, el))
            elif t in SKILLS:
                out.append(("skill", t))
            elif t in PROCEDURES:
                out.append(("call", t))
            else:
                raise SyntaxError(t)
        return out

    return stmts()


class HookEpisode:
    def __init__(self, dom, seed, fuel, trace=False):
        self.dom, self.seed, self.fuel = dom, seed, fuel
        self.rng, self.block_xy = dom.reset(seed)
        self.steps = self.sim_steps = 0
        self.reward = 0.0
        self.procs = {"pick_up_hook": parse(PICK_UP_HOOK)}
        self.hook_grasped_ever = False
        self.aligned_ever = False
        self.counts = {s: 0 for s in SKILLS}
        self.trace = [] if trace else None

    def no_fuel(self):
        return self.steps >= self.fuel

    def skill(self, name):
        if self.no_fuel():
            return
        d = self.dom
        if name != "idle":
            d.step(d.skill_action(name))
            self.sim_steps += 1
        self.steps += 1
        self.counts[name] += 1
        if d.block_at_goal():
            self.reward = 1.0
        self.hook_grasped_ever |= d.hook_grasped()
        if self.trace is not None:
            self.trace.append({"t": self.steps, "skill": name, "grip": d.grip.round(5).tolist(),
                               "block": d.block.round(5).tolist(), "hook": d.hook.round(5).tolist(),
                               "hook_quat": d.hook_quat.round(5).tolist(),
                               "fingers": d.fingers.round(5).tolist(),
                               "pred": {p: d.pred(p) for p in PREDICATES}})

    def run(self, stmts):
        for s in stmts:
            if self.no_fuel():
                return
            k = s[0]
            if k == "skill":
                self.skill(s[1])
            elif k == "call":
                self.run(self.procs[s[1]])
            elif k == "if":
                c = self.dom.pred(s[1][0]) != s[1][1]
                if c:
                    self.run(s[2])
                elif s[3] is not None:
                    self.run(s[3])
            elif k == "while":
                while not self.no_fuel() and (self.dom.pred(s[1][0]) != s[1][1]):
                    self.run(s[2])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", default="0..100")
    ap.add_argument("--fuel", type=int, default=200)
    ap.add_argument("--out", type=Path)
    ap.add_argument("--trace", default="")
    args = ap.parse_args()
    a, b = (int(x) for x in args.seeds.split(".."))
    trace_seeds = {int(x) for x in args.trace.split(",") if x}
    dom = HookDomain()
    prog = parse(HOOK_PROGRAM)
    recs = []
    t0 = time.perf_counter()
    for seed in range(a, b):
        ep = HookEpisode(dom, seed, args.fuel, seed in trace_seeds)
        ep.run(prog)
        recs.append({"seed": seed, "reward": ep.reward, "success": ep.reward == 1.0,
                     "env_success_at_end": bool(dom.env_success()), "steps": ep.steps,
                     "sim_steps": ep.sim_steps, "hook_grasped_ever": bool(ep.hook_grasped_ever),
                     "block_xy": ep.block_xy.round(5).tolist(), "final_block": dom.block.round(4).tolist(),
                     "final_hook": dom.hook.round(4).tolist(), "skill_counts": ep.counts})
        if ep.trace is not None:
            (HERE / "runs").mkdir(exist_ok=True)
            (HERE / "runs" / f"hook-trace-seed{seed}.json").write_text(json.dumps(
                {"seed": seed, "block_xy": ep.block_xy.tolist(), "trace": ep.trace}, indent=1))
    wall = time.perf_counter() - t0
    n = len(recs)
    k = sum(r["success"] for r in recs)
    ke = sum(r["env_success_at_end"] for r in recs)
    lo, hi = wilson(k, n)
    sim = sum(r["sim_steps"] for r in recs)
    summary = {"versions": versions(), "n": n, "fuel": args.fuel, "successes": k, "success_rate": k / n,
               "wilson95": [lo, hi], "env_success_at_end": ke,
               "mean_steps": float(np.mean([r["steps"] for r in recs])),
               "hook_grasped_rate": float(np.mean([r["hook_grasped_ever"] for r in recs])),
               "initial_gripper_xpos": dom.initial_gripper_xpos.round(6).tolist(),
               "initial_hook_site": None, "skill_steps_per_s": sim / wall}
    dom.reset(0)
    summary["initial_hook_site"] = dom.hook.round(6).tolist()
    summary["initial_block_z"] = round(float(dom.block[2]), 6)
    print(f"hook n={n}: success (block_at_goal 3 cm) {k}/{n} = {k / n:.3f} [{lo:.3f}, {hi:.3f}], "
          f"env success at end (5 cm) {ke}/{n}, mean steps {summary['mean_steps']:.1f}, "
          f"hook grasped {summary['hook_grasped_rate']:.2f}, {summary['skill_steps_per_s']:.0f} steps/s")
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps({"summary": summary, "records": recs}, indent=1))


if __name__ == "__main__":
    main()
