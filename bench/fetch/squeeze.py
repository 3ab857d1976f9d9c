"""Closing the fingers on a block that is turned about the vertical (dev-only, MuJoCo side).

A flat block is put right under the open gripper, turned by `yaw` degrees, the gripper goes down as
`move_down` does and then closes (`close_gripper`) ten times. Per yaw: finger 0 after every close,
whether `gripper_are_open` still holds at the end (the program would close forever: a jam), and the
block's yaw at the end. The test `a_turned_block_is_grasped_as_in_mujoco_up_to_10_degrees_and_jams_from_20` (`src/domains/fetch/tests.rs`) runs the same in rapier.

    .venv-bench/bin/python bench/fetch/squeeze.py [--yaws 0,15,30,40,45]
"""

from __future__ import annotations

import argparse
import math
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from reference import FetchDomain, OBJ_Z  # noqa: E402


def yaw_of(q) -> float:
    """The heading of the block's x axis, modulo 90 degrees."""
    w, x, y, z = q
    ax = np.array([1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)])
    return math.degrees(math.atan2(ax[1], ax[0])) % 90.0


def run(dom: FetchDomain, yaw: float) -> dict:
    dom.reset(0)
    m, d = dom.model, dom.data
    qadr = m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "object0:joint")]
    d.qpos[qadr:qadr + 2] = dom.grip[:2]
    d.qpos[qadr + 2] = OBJ_Z
    h = math.radians(yaw) / 2
    d.qpos[qadr + 3:qadr + 7] = [math.cos(h), 0, 0, math.sin(h)]
    mujoco.mj_forward(m, d)
    dom.obs = dom.env._get_obs()
    dom._cache()
    dom.step(dom.skill_action("open_gripper"))
    downs = 0
    while not dom.block_inside_gripper() and downs < 12:
        dom.step(dom.skill_action("move_down"))
        downs += 1
    fingers = []
    for _ in range(10):
        dom.step(dom.skill_action("close_gripper"))
        fingers.append(float(dom.fingers[0]))
    body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "object0")
    return {
        "yaw": yaw,
        "downs": downs,
        "fingers": fingers,
        "open_at_end": dom.gripper_are_open(),
        "grasped_at_end": dom.block_is_grasped(),
        "yaw_at_end": yaw_of(d.xquat[body]),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--yaws", default="0,10,20,30,35,40,45")
    ap.add_argument("--friction", type=float, default=None,
                    help="set the sliding friction of the finger pads and the block (default: the model's, 1)")
    ap.add_argument("--cone", choices=("pyramidal", "elliptic"), default=None)
    a = ap.parse_args()
    dom = FetchDomain()
    m = dom.model
    if a.friction is not None:
        for name in ("robot0:r_gripper_finger_link", "robot0:l_gripper_finger_link", "object0"):
            body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)
            for g in range(m.ngeom):
                if m.geom_bodyid[g] == body:
                    m.geom_friction[g][0] = a.friction
    if a.cone is not None:
        m.opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC if a.cone == "elliptic" else mujoco.mjtCone.mjCONE_PYRAMIDAL
    print("| yaw | finger 0 after closes 1, 2, 5, 10 | open at the end (jam) | grasped | yaw at the end |")
    print("|---:|---|---|---|---:|")
    for yaw in (float(y) for y in a.yaws.split(",")):
        r = run(dom, yaw)
        f = r["fingers"]
        print(f"| {yaw:.0f} | {f[0]:.4f}, {f[1]:.4f}, {f[4]:.4f}, {f[9]:.4f} | {r['open_at_end']} "
              f"| {r['grasped_at_end']} | {r['yaw_at_end']:.1f} |")


if __name__ == "__main__":
    main()
