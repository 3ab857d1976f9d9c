"""Type stubs of the Rust extension ``regusc._native`` (re-exported by ``regusc``)."""

from collections.abc import Iterable, Sequence
from os import PathLike
from typing import Any, Literal, TypedDict, final

__all__ = [
    "CompileError",
    "Diagnostic",
    "Episode",
    "EvalResult",
    "Program",
    "RunResult",
    "SynthInterrupted",
    "SynthResult",
    "WorldError",
    "__version__",
    "check",
    "compile",
    "domains",
    "synth",
    "tasks",
    "world",
]

__version__: str

class CompileError(ValueError):
    """A program that does not compile; ``diagnostics`` holds every diagnostic."""

    diagnostics: list[Diagnostic]

class WorldError(ValueError):
    """A world file that does not parse or does not fit the task."""

    diagnostics: list[Diagnostic]

class SynthInterrupted(KeyboardInterrupt):
    """Ctrl-C stopped :func:`synth`; ``result`` holds the best program so far."""

    result: SynthResult

@final
class Diagnostic:
    """One problem of a program: code, severity, message, 1-based place, label, hint."""

    code: str
    severity: Literal["error", "warning"]
    message: str
    file: str | None
    line: int | None
    column: int | None
    end_line: int | None
    end_column: int | None
    label: str | None
    hint: str | None
    notes: list[str]
    rendered: str
    @property
    def is_error(self) -> bool: ...

_TerminatedBy = Literal["end", "return", "fuel", "goal", "failure", "limit", "cancelled", "annotation"]

@final
class RunResult:
    """One run: reward, fuel counter, skills, why it stopped, success, task, seed."""

    reward: float
    steps: int
    skills: int
    terminated_by: _TerminatedBy
    success: bool
    task: str
    seed: int | None
    def to_dict(self) -> dict[str, Any]: ...

@final
class EvalResult:
    """Many runs: per-seed lists in the order of ``seeds`` and the summary figures."""

    task: str
    seeds: list[int]
    rewards: list[float]
    steps: list[int]
    skills: list[int]
    terminated_by: list[_TerminatedBy]
    successes: list[bool]
    mean_reward: float
    std_reward: float
    success_rate: float
    @property
    def episodes(self) -> int: ...
    def __len__(self) -> int: ...
    def to_dict(self) -> dict[str, Any]: ...

@final
class Program:
    """A checked program of one domain, made by :func:`compile`."""

    @property
    def env(self) -> str: ...
    @property
    def tasks(self) -> list[str]: ...
    @property
    def source(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def warnings(self) -> list[Diagnostic]: ...
    def run(
        self,
        task: str | None = None,
        *,
        seed: int | None = None,
        world: str | None = None,
        body: str | None = None,
    ) -> RunResult:
        """Run once from ``seed`` (default 0) or from ``world`` (a world file's text);
        ``body`` as ``regusc run --body`` (ant: planar, quadruped; fetch: rapier, mujoco)."""
    def eval(
        self,
        task: str | None = None,
        *,
        seeds: Iterable[int] | None = None,
        threads: int | None = None,
        body: str | None = None,
    ) -> EvalResult:
        """Run on every seed (default ``range(1000)``) in parallel, the GIL released."""

class _Validation(TypedDict):
    seeds: range
    counted: int
    mean_reward: float
    success_rate: float
    first_failure: int | None

class _Holdout(_Validation):
    # The held-out worlds larger than the default (Karel's scalable tasks), else None.
    larger: _Validation | None

class _Selection(TypedDict):
    seeds: range
    counted: int
    candidates: int
    rank: int
    mean_reward: float
    first_mean_reward: float

class _Companion(_Validation):
    # The program on the held-out seeds of another task it is also meant for (highway: the
    # other density), counted as `holdout` is (highway: success is no crash).
    task: str

class _CurvePoint(TypedDict):
    round: int
    rollouts: int
    best: float
    programs: int
    env_steps: int
    seconds: float

@final
class SynthResult:
    """The synthesized program (``source``, annotated, with its header) and the search's figures."""

    @property
    def env(self) -> str: ...
    @property
    def task(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def source(self) -> str: ...
    @property
    def found(self) -> bool: ...
    @property
    def search_seeds(self) -> list[int]: ...
    @property
    def check_seeds(self) -> list[int]: ...
    @property
    def search_reward(self) -> float: ...
    @property
    def selection(self) -> _Selection | None: ...
    @property
    def holdout(self) -> _Holdout | None: ...
    @property
    def companions(self) -> list[_Companion]: ...
    @property
    def success_rate(self) -> float | None: ...
    @property
    def wall_seconds(self) -> float: ...
    @property
    def programs_evaluated(self) -> int: ...
    @property
    def environment_steps(self) -> int: ...
    @property
    def rollouts(self) -> int: ...
    @property
    def rounds(self) -> int: ...
    @property
    def timed_out(self) -> bool: ...
    @property
    def cancelled(self) -> bool: ...
    @property
    def curve(self) -> list[_CurvePoint]: ...
    def to_dict(self) -> dict[str, Any]: ...
    def compile(self) -> Program: ...

@final
class Episode:
    """One task of one domain stepped a skill application at a time (``regusc.gym``'s core)."""

    def __new__(cls, env: str, task: str, *, render: bool = False) -> Episode: ...
    @property
    def env(self) -> str: ...
    @property
    def task(self) -> str: ...
    @property
    def observations(self) -> list[str]: ...
    @property
    def actions(self) -> list[str]: ...
    def reset(self, seed: int, *, world: str | None = None) -> tuple[bytes, dict[str, Any]]: ...
    def step(self, action: int) -> tuple[bytes, float, bool, bool, dict[str, Any]]: ...
    def done(self) -> tuple[bool, bool]: ...
    def ansi(self) -> str | None: ...
    def svg(self) -> str: ...
    def rgb(self) -> tuple[int, int, bytes]: ...

def domains() -> list[str]:
    """The names of every domain."""

def tasks(env: str) -> list[str]:
    """The task names of a domain."""

def world(env: str, task: str, seed: int = 0) -> str:
    """The seeded initial state of a task as a world file's text."""

def check(
    source: str,
    env: str | None = None,
    *,
    name: str | None = None,
    lib: Sequence[str | PathLike[str]] | None = None,
    sketch: bool = False,
) -> list[Diagnostic]:
    """Every diagnostic of a program, in source order."""

def compile(
    source: str,
    env: str | None = None,
    *,
    name: str | None = None,
    lib: Sequence[str | PathLike[str]] | None = None,
    check_annotations: bool = False,
) -> Program:
    """A checked program; raises :class:`CompileError` on errors."""

def synth(
    env: str,
    task: str,
    seed: int = 0,
    timeout: float | None = None,
    **options: Any,
) -> SynthResult:
    """Synthesize a program for ``task`` from its rewards (the ``regusc synth`` options as keywords)."""
