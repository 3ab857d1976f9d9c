#!/usr/bin/env python3
"""Dev-only: measure the MuJoCo Fetch facts the rapier3d port needs.

    .venv-bench/bin/python bench/fetch/measure.py --out bench/fetch/runs/facts.json

Model constants (geometry, masses, friction, joints, actuators, weld), finger
open/close traces per env step, the mocap weld's lag, and grasp statistics
(finger positions while grasped, what a slip does) over a few seeds. Single process.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import reference as R  # noqa: E402
import mujoco  # noqa: E402

HERE = Path(__file__).resolve().parent


def r6(x):
    if isinstance(x, (list, tuple, np.ndarray)):
        return [r6(v) for v in x]
    if isinstance(x, (np.bool_, bool)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    return round(float(x), 6)


def nid(m, kind, name):
    return mujoco.mj_name2id(m, kind, name)


def model_facts(dom: R.FetchDomain):
    m, d = dom.model, dom.data
    J, B, G, S = mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_GEOM, mujoco.mjtObj.mjOBJ_SITE
    env = dom.env
    dom.reset(0)
    facts = {}
    facts["timestep"] = r6(m.opt.timestep)
    facts["n_substeps"] = int(env.n_substeps)
    facts["step_dt"] = r6(m.opt.timestep * env.n_substeps)
    facts["integrator"] = ["Euler", "RK4", "implicit", "implicitfast"][m.opt.integrator]
    facts["cone"] = ["pyramidal", "elliptic"][m.opt.cone]
    facts["solver"] = ["PGS", "CG", "Newton"][m.opt.solver]
    facts["solver_iterations"] = int(m.opt.iterations)
    facts["gravity"] = r6(m.opt.gravity)
    facts["initial_grip_site_xyz"] = r6(env.initial_gripper_xpos)
    facts["initial_gripper_link_body_xyz"] = r6(d.xpos[nid(m, B, "robot0:gripper_link")])
    facts["initial_finger_qpos_r_l"] = r6(dom.fingers)
    facts["block_rest_site_z_height_offset"] = r6(env.height_offset)
    # table: the single geom of body table0
    tb = nid(m, B, "table0")
    tgeoms = [i for i in range(m.ngeom) if m.geom_bodyid[i] == tb]
    t = tgeoms[0]
    facts["table"] = {
        "center": r6(d.geom_xpos[t]), "half_size": r6(m.geom_size[t]),
        "top_z": r6(d.geom_xpos[t][2] + m.geom_size[t][2]),
        "friction": r6(m.geom_friction[t]), "condim": int(m.geom_condim[t]),
        "solref": r6(m.geom_solref[t]), "solimp": r6(m.geom_solimp[t]), "margin": r6(m.geom_margin[t]),
    }
    bg = nid(m, G, "object0")
    bb = nid(m, B, "object0")
    bj = nid(m, J, "object0:joint")
    facts["block"] = {
        "half_size": r6(m.geom_size[bg]), "mass": r6(m.body_mass[bb]),
        "inertia_diag": r6(m.body_inertia[bb]),
        "friction_slide_torsion_roll": r6(m.geom_friction[bg]), "condim": int(m.geom_condim[bg]),
        "solref": r6(m.geom_solref[bg]), "solimp": r6(m.geom_solimp[bg]), "margin": r6(m.geom_margin[bg]),
        "free_joint_damping": r6(m.dof_damping[m.jnt_dofadr[bj]]),
        "spawn_qpos_z": R.OBJ_Z,
    }
    fingers = {}
    for side in ("r", "l"):
        j = nid(m, J, f"robot0:{side}_gripper_finger_joint")
        b = nid(m, B, f"robot0:{side}_gripper_finger_link")
        g = nid(m, G, f"robot0:{side}_gripper_finger_link")
        dof = m.jnt_dofadr[j]
        fingers[side] = {
            "qpos_index_in_artifact_obs": 3 if side == "r" else 4,
            "joint_axis_local": r6(m.jnt_axis[j]), "range": r6(m.jnt_range[j]),
            "armature": r6(m.dof_armature[dof]), "damping": r6(m.dof_damping[dof]),
            "stiffness": r6(m.jnt_stiffness[j]), "frictionloss": r6(m.dof_frictionloss[dof]),
            "solref_limit": r6(m.jnt_solref[j]), "solimp_limit": r6(m.jnt_solimp[j]),
            "body_mass": r6(m.body_mass[b]), "body_inertia": r6(m.body_inertia[b]),
            "body_pos_in_gripper_link": r6(m.body_pos[b]),
            "geom_pos_in_finger_body": r6(m.geom_pos[g]), "geom_half_size": r6(m.geom_size[g]),
            "geom_friction": r6(m.geom_friction[g]), "geom_condim": int(m.geom_condim[g]),
            "geom_solref": r6(m.geom_solref[g]), "geom_solimp": r6(m.geom_solimp[g]),
            "geom_margin": r6(m.geom_margin[g]),
        }
    facts["fingers"] = fingers
    acts = []
    for i in range(m.nu):
        a = m.actuator(i)
        acts.append({
            "name": a.name, "order_in_ctrl": i,
            "type": "position (gain kp, bias -kp*q)", "kp": r6(a.gainprm[0]), "biasprm": r6(a.biasprm[:3]),
            "ctrlrange": r6(a.ctrlrange), "ctrllimited": bool(a.ctrllimited[0]),
            "forcelimited": bool(a.forcelimited[0]), "gear": r6(a.gear[0]),
        })
    facts["finger_actuators"] = acts
    facts["gripper_command_mapping"] = (
        "both actuators get ctrl = qpos(own joint) + a4 (a4 = action[3] clipped to [-1,1]), "
        "then MuJoCo clamps ctrl to ctrlrange [0, 0.2]; force = kp*(ctrl - q) with kp = 30000, "
        "no force limit. So a4 = -1 -> ctrl 0 (squeeze, force -30000*q); a4 = +1 -> ctrl 0.2 "
        "(opens against the joint limit 0.05); a4 = 0 -> ctrl = q at the start of the step (hold, "
        "no squeeze force beyond what the step's motion builds up)."
    )
    eq = 0
    facts["mocap_weld"] = {
        "body1": "robot0:mocap", "body2": "robot0:gripper_link",
        "solref": r6(m.eq_solref[eq]), "solimp": r6(m.eq_solimp[eq][:5]),
        "wrist_quat_fixed": [1.0, 0.0, 1.0, 0.0],
        "per_step_rule": "mocap_pos := gripper_link body xpos + 0.05*clip(a[:3]) at the start of each env step "
                         "(reset_mocap2body_xpos), then 20 substeps; the weld pulls the body toward it",
        "grip_site_offset_from_gripper_link_world": r6(d.site_xpos[nid(m, S, "robot0:grip")] - d.xpos[nid(m, B, "robot0:gripper_link")]),
    }
    robot_dofs = [m.jnt_dofadr[j] for j in range(m.njnt) if m.joint(j).name.startswith("robot0:")]
    facts["arm_joint_armature_damping"] = {
        m.joint(j).name: [r6(m.dof_armature[m.jnt_dofadr[j]]), r6(m.dof_damping[m.jnt_dofadr[j]])]
        for j in range(m.njnt) if m.joint(j).name.startswith("robot0:")
    }
    del robot_dofs
    return facts


def finger_traces(dom: R.FetchDomain):
    """Finger qpos per env step: open from the reset pose, hold, close on nothing, and
    close on the block (gripper lowered around it first)."""
    out = {}
    dom.reset(0)
    seq = []
    for k in range(8):
        dom.step([0, 0, 0, 1.0]); seq.append(r6(dom.fingers))
    out["open_from_reset_a4=+1"] = seq
    seq = []
    for k in range(8):
        dom.step([0, 0, 0, 0.0]); seq.append(r6(dom.fingers))
    out["then_hold_a4=0"] = seq
    seq = []
    for k in range(8):
        dom.step([0, 0, 0, -1.0]); seq.append(r6(dom.fingers))
    out["then_close_on_nothing_a4=-1"] = seq
    seq = []
    for k in range(6):
        dom.step([0, 0, 0, 1.0]); seq.append(r6(dom.fingers))
    out["then_reopen_a4=+1"] = seq

    # close on the block: go above it with the program's skills until inside with fingers open
    dom.reset(1)
    log = []
    for _ in range(60):
        if dom.block_below_gripper():
            if dom.gripper_are_open():
                if dom.block_inside_gripper():
                    break
                a = dom.skill_action("move_down")
            else:
                a = dom.skill_action("open_gripper")
        else:
            a = dom.skill_action("move_to_block")
        dom.step(a)
    # settle fully open: more open steps, then hold
    out["before_close_on_block"] = {"fingers": r6(dom.fingers), "grip": r6(dom.grip), "block": r6(dom.block)}
    seq = []
    for k in range(10):
        dom.step([0, 0, 0, -1.0])
        seq.append({"fingers": r6(dom.fingers), "sum": r6(dom.fingers.sum()), "block": r6(dom.block),
                    "grasped": bool(dom.block_is_grasped()), "open": bool(dom.gripper_are_open())})
    out["close_on_block_a4=-1"] = seq
    # lift with the grip closed: does it hold, and finger values while carrying
    seq = []
    for k in range(6):
        dom.step([0, 0, 1.0, -1.0])
        seq.append({"fingers": r6(dom.fingers), "grip_z": r6(dom.grip[2]), "block_z": r6(dom.block[2]),
                    "grasped": bool(dom.block_is_grasped())})
    out["lift_5cm_per_step_a4=-1"] = seq
    # one slip step while held in the air, then the program's next command (close)
    seq = []
    for k, a4 in enumerate([1.0, -1.0, -1.0, -1.0, -1.0]):
        dom.step([0, 0, 0, a4])
        seq.append({"a4": a4, "fingers": r6(dom.fingers), "grip_z": r6(dom.grip[2]), "block_z": r6(dom.block[2]),
                    "inside": bool(dom.block_inside_gripper()), "grasped": bool(dom.block_is_grasped())})
    out["in_air_one_open_step_then_close"] = seq
    # same, but the next command holds (a4 = 0)
    return out


def mocap_lag(dom: R.FetchDomain):
    """Constant commands of 5 cm/step along x, y, z: grip-site displacement per step
    and the lag of the grip site behind the commanded target."""
    res = {}
    m, d = dom.model, dom.data
    for axis, name in ((0, "x"), (1, "y"), (2, "z"), (-3, "-z")):
        dom.reset(0)
        a = np.zeros(4)
        a[abs(axis) if axis >= 0 else 2] = 1.0 if axis >= 0 else -1.0
        rows = []
        prev = dom.grip.copy()
        for k in range(8):
            target = prev + 0.05 * a[:3]
            dom.step(a)
            disp = dom.grip - prev
            rows.append({"step": k + 1, "disp": r6(disp), "lag_vs_prev_plus_5cm": r6(target - dom.grip),
                         "mocap_minus_grip": r6(d.mocap_pos[0] - dom.grip)})
            prev = dom.grip.copy()
        res[name] = rows
    # P-controller convergence: move_to a point 20 cm away in x with gain 10
    dom.reset(0)
    goal = dom.grip + np.array([0.2, 0.0, 0.0])
    rows = []
    for k in range(15):
        a = dom.move_action(goal, 0.0)
        dom.step(a)
        rows.append({"step": k + 1, "a_x_clipped": r6(min(1.0, a[0])), "err": r6(goal - dom.grip)})
    res["p_control_20cm_x"] = rows
    # and stopping: after 5 steps at +1 in x, 5 steps of zero command
    dom.reset(0)
    for k in range(5):
        dom.step([1.0, 0, 0, 0])
    rows = []
    prev = dom.grip.copy()
    for k in range(5):
        dom.step([0, 0, 0, 0])
        rows.append(r6(dom.grip - prev)); prev = dom.grip.copy()
    res["overshoot_after_stop_disp_per_step"] = rows
    return res


def grasp_stats(dom: R.FetchDomain, seeds, slip):
    f_grasped, f_carry, sums = [], [], []
    f_carry_all, asym = [], []  # every carrying step (move_to_goal, no slip, block inside), whatever finger0 is
    slip_rows = []
    closed_open_rows = []
    for s in seeds:
        ep = R.Episode(dom, s, slip, R.DEFAULT_FUEL, trace=True)
        ep.run_stmts(R.Parser(R.PICK_AND_PLACE).program())
        tr = ep.trace
        for i, row in enumerate(tr):
            p = row["pred"]
            if p["block_is_grasped"]:
                f_grasped.append(row["fingers"][0]); sums.append(sum(row["fingers"]))
                if row["skill"] == "move_to_goal":
                    f_carry.append(row["fingers"][0])
            if row["skill"] == "move_to_goal" and not row["slip"] and p["block_inside_gripper"]:
                f_carry_all.append(row["fingers"][0]); asym.append(row["fingers"][0] - row["fingers"][1])
            if p["block_inside_gripper"] and not p["gripper_are_open"] and not p["gripper_are_closed"]:
                closed_open_rows.append(row["fingers"][0])
            if row["slip"]:
                # follow the next non-idle steps until the block leaves the gripper or is regrasped
                after = [r for r in tr[i + 1:] if r["skill"] != "idle"][:6]
                lost_now = not p["block_inside_gripper"]
                regrasp = any(r["pred"]["block_is_grasped"] for r in after[:3])
                lost_later = any(not r["pred"]["block_inside_gripper"] for r in after[:3])
                slip_rows.append({"seed": s, "t": row["t"], "skill": row["skill"],
                                  "after_slip": {"finger0": row["fingers"][0], "inside": p["block_inside_gripper"],
                                                 "grasped": p["block_is_grasped"], "open": p["gripper_are_open"]},
                                  "next_skills": [r["skill"] for r in after[:3]],
                                  "lost_immediately": lost_now,
                                  "regrasped_within_3": (not lost_now) and regrasp and not lost_later,
                                  "lost_within_3": lost_now or lost_later})
    fg = np.array(f_grasped)
    return {
        "seeds": [min(seeds), max(seeds) + 1], "slip": slip,
        "finger0_while_grasped": {"n": len(fg), "min": r6(fg.min()), "p5": r6(np.percentile(fg, 5)),
                                  "median": r6(np.median(fg)), "p95": r6(np.percentile(fg, 95)), "max": r6(fg.max())},
        "finger0_while_carrying_move_to_goal": {"min": r6(min(f_carry)), "median": r6(np.median(f_carry)),
                                                "max": r6(max(f_carry))} if f_carry else None,
        "finger0_every_carry_step_inside_no_slip": {"n": len(f_carry_all), "min": r6(min(f_carry_all)),
                                                    "median": r6(np.median(f_carry_all)), "max": r6(max(f_carry_all)),
                                                    "n_above_0.027": int(sum(f > 0.027 for f in f_carry_all))},
        "finger_r_minus_l_while_carrying": {"min": r6(min(asym)), "median": r6(np.median(asym)), "max": r6(max(asym))},
        "finger_sum_while_grasped": {"min": r6(min(sums)), "median": r6(np.median(sums)), "max": r6(max(sums))},
        "steps_inside_and_neither_open_nor_closed(0.027 exactly)": len(closed_open_rows),
        "slip_events": len(slip_rows),
        "slip_lost_immediately": sum(r["lost_immediately"] for r in slip_rows),
        "slip_regrasped_within_3_steps": sum(r["regrasped_within_3"] for r in slip_rows),
        "slip_lost_within_3_steps": sum(r["lost_within_3"] for r in slip_rows),
        "slip_by_skill": {k: sum(r["skill"] == k for r in slip_rows) for k in R.SKILLS},
        "slip_rows": slip_rows,
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", type=Path, default=HERE / "runs" / "facts.json")
    ap.add_argument("--stat-seeds", default="0..60")
    args = ap.parse_args()
    dom = R.FetchDomain()
    facts = {"versions": R.versions(), "model": model_facts(dom), "fingers": finger_traces(dom),
             "mocap": mocap_lag(dom), "grasp": grasp_stats(dom, R.parse_seeds(args.stat_seeds), 0.2)}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(facts, indent=1))
    g = dict(facts["grasp"]); g.pop("slip_rows")
    print(json.dumps({k: v for k, v in facts.items() if k != "grasp"}, indent=1))
    print(json.dumps(g, indent=1))


if __name__ == "__main__":
    main()
