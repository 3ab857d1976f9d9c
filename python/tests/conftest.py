"""Shared fixtures: the repository's program library, read in place."""

from pathlib import Path

import pytest

#: The repository's root (python/tests/ is two levels below it).
ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def programs() -> Path:
    return ROOT / "programs"


def read(path: Path) -> str:
    return path.read_text(encoding="utf-8")


#: The pick-and-place program synthesized with the default gripper until 2026-12-25
#: (`git log programs/fetch/pickAndPlace.regus`): it opens only after losing the block, never
#: before its first `moveDown`, so it grasps with the default gripper (open at reset, one close)
#: and fails every seed with MuJoCo's fingers (closed at reset), as it does in MuJoCo (1 of 300
#: seeds, bench/fetch.md).
NEVER_OPENS = """import fetch;

while (not atGoal(block)) {
    if (belowGripper(block)) {
        if (inGripper(block)) {
            if (not grasped(block)) {
                closeGripper();
            }
            if (not inGripper(block)) {
                if (not belowGripper(block)) {
                    closeGripper();
                    moveAbove(block);
                }
                openGripper();
            } else {
                moveToGoal(block);
            }
        } else {
            moveDown(block);
        }
    } else {
        moveAbove(block);
    }
    idle();
}
"""
