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
