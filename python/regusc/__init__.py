"""ReGuS from Python: check, compile, run, evaluate and synthesize robot-control programs.

The functions and classes here are the Rust library's own pipeline (``regusc._native``), not a
wrapper around the ``regusc`` binary::

    >>> import regusc
    >>> [d.code for d in regusc.check("turnleft();", env="karel")]
    ['E0101']
    >>> p = regusc.compile("import karel; move();")
    >>> p.run(task="maze", seed=3).terminated_by
    'end'

- :func:`check` returns every diagnostic of a program; :func:`compile` returns a
  :class:`Program` or raises :class:`CompileError` (whose ``.diagnostics`` say what is wrong);
- :meth:`Program.run` runs it once (a seed or a world file), :meth:`Program.eval` on many seeds
  in parallel with the GIL released;
- :func:`synth` synthesizes a program for a task from its rewards; Ctrl-C stops it and raises
  :class:`SynthInterrupted` (a ``KeyboardInterrupt``) whose ``.result`` holds the best so far;
- :func:`domains` and :func:`tasks` list what exists; :func:`world` writes a seeded initial
  state as a world file's text;
- ``regusc.gym`` (needs ``gymnasium`` and ``numpy``) registers a Gymnasium environment for every
  task of every domain, ``regusc/<Domain>-<task>-v0``.
"""

from regusc._native import (
    CompileError,
    Diagnostic,
    EvalResult,
    Program,
    RunResult,
    SynthInterrupted,
    SynthResult,
    WorldError,
    __version__,
    check,
    compile,
    domains,
    synth,
    tasks,
    world,
)

__all__ = [
    "CompileError",
    "Diagnostic",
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
