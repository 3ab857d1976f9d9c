"""Gymnasium environments over every regusc domain, one per task.

Importing this module registers ``regusc/<Domain>-<task>-v0`` for every task of every domain
(``regusc/Karel-maze-v0``, ``regusc/MiniGrid-doorKey8x8-v0``, ``regusc/Highway-highway-v0``,
``regusc/Fetch-pickAndPlace-v0``, ``regusc/Ant-antU-v0``, ...), so both
``regusc.gym.make(id)`` and ``gymnasium.make(id)`` work::

    import gymnasium, regusc.gym
    env = gymnasium.make("regusc/Karel-maze-v0", render_mode="ansi")
    obs, info = env.reset(seed=3)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

- an action is one skill application, ``Discrete`` over the domain's skills applied to every
  object their types admit, in the synthesizer's order (``env.unwrapped.action_names``:
  ``move()``, ``pickUp(marker)``, ...);
- the observation is the synthesizer's abstract state, one bit per predicate instance, as a
  ``MultiBinary`` (``env.unwrapped.observation_names``: ``frontIsClear()``, ...);
- the reward of a step is the domain's reward of that skill, so an episode's return is the
  reward ``regusc run`` reports less the domain's initial reward (``info["initial_reward"]`` at
  reset); the task's own end (goal, failure, a crash) terminates, spent fuel (or the stall guard)
  truncates; ``info`` holds the fuel counter ``steps`` and, at the end, ``terminated_by`` and
  ``success``;
- ``reset(seed=n)`` starts from the seeded initial state ``n``, the state ``regusc run --seed n``
  starts from; without a seed, the next one is drawn from the environment's ``np_random``;
  ``reset(options={"world": text})`` starts from a world file's text (``regusc.world`` writes
  one), a ``regusc.WorldError`` if it does not load or fit the task;
- ``render_mode="ansi"`` draws the state as ``regusc run --render`` does; ``"rgb_array"``
  rasterizes the domain's SVG picture (``regusc run --svg``) as an ``(H, W, 3)`` ``uint8``
  array, without its text captions.
"""

from __future__ import annotations

from typing import Any, SupportsFloat

import gymnasium
import numpy as np
from gymnasium import spaces

from regusc import _native

__all__ = ["ReGuSEnv", "env_id", "ids", "make"]

#: How each domain is spelt in environment ids.
_DISPLAY = {
    "karel": "Karel",
    "minigrid": "MiniGrid",
    "highway": "Highway",
    "fetch": "Fetch",
    "ant": "Ant",
}

#: The largest seed drawn for an unseeded reset (the domain takes a u64; numpy draws int64).
_SEED_BOUND = 2**63 - 1


def env_id(env: str, task: str) -> str:
    """The Gymnasium id of ``task`` of domain ``env``: ``regusc/Karel-maze-v0``."""
    return f"regusc/{_DISPLAY.get(env, env.capitalize())}-{task}-v0"


class ReGuSEnv(gymnasium.Env[np.ndarray, np.int64]):
    """One task of one regusc domain as a Gymnasium environment (see the module's docs)."""

    metadata = {"render_modes": ["ansi", "rgb_array"], "render_fps": 4}

    def __init__(self, env: str, task: str, render_mode: str | None = None) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"unknown render_mode {render_mode!r}: the modes are "
                + ", ".join(self.metadata["render_modes"])
            )
        self._episode = _native.Episode(env, task, render=render_mode == "ansi")
        self.render_mode = render_mode
        self.domain = self._episode.env
        self.task = self._episode.task
        self.observation_names: list[str] = self._episode.observations
        self.action_names: list[str] = self._episode.actions
        self.observation_space = spaces.MultiBinary(len(self.observation_names))
        self.action_space = spaces.Discrete(len(self.action_names))
        self._started = False

    @staticmethod
    def _observation(bits: bytes) -> np.ndarray:
        return np.frombuffer(bits, dtype=np.int8).copy()

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        world = (options or {}).get("world")
        if world is not None:
            bits, info = self._episode.reset(0, world=world)
            self._started = True
            return self._observation(bits), info
        if seed is not None:
            if seed < 0:
                raise ValueError(f"seed must be 0 or more, not {seed}")
            state = seed
        else:
            state = int(self.np_random.integers(0, _SEED_BOUND))
        bits, info = self._episode.reset(state)
        info["seed"] = state
        self._started = True
        return self._observation(bits), info

    def step(
        self, action: np.int64 | int
    ) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        if not self._started:
            raise RuntimeError("call reset() before step()")
        if not self.action_space.contains(action):
            raise ValueError(f"action {action!r} is not in {self.action_space}")
        bits, reward, terminated, truncated, info = self._episode.step(int(action))
        return self._observation(bits), float(reward), terminated, truncated, info

    def render(self) -> str | np.ndarray | None:  # type: ignore[override]
        if self.render_mode is None:
            gymnasium.logger.warn(
                "render() without a render_mode: pass render_mode='ansi' or 'rgb_array'"
            )
            return None
        if not self._started:
            raise RuntimeError("call reset() before render()")
        if self.render_mode == "ansi":
            return self._episode.ansi()
        width, height, pixels = self._episode.rgb()
        return np.frombuffer(pixels, dtype=np.uint8).reshape(height, width, 3).copy()

    def svg(self) -> str:
        """The current state as the domain's SVG picture."""
        return self._episode.svg()


def ids() -> list[str]:
    """Every registered id, domain by domain, in each domain's task order."""
    return [env_id(env, task) for env in _native.domains() for task in _native.tasks(env)]


def _register() -> None:
    for env in _native.domains():
        for task in _native.tasks(env):
            name = env_id(env, task)
            if name not in gymnasium.registry:
                gymnasium.register(
                    id=name,
                    entry_point="regusc.gym:ReGuSEnv",
                    kwargs={"env": env, "task": task},
                )


def make(id: str, **kwargs: Any) -> gymnasium.Env:
    """``gymnasium.make`` for a regusc id; an unknown id is a ``ValueError`` naming the ids."""
    if id not in gymnasium.registry:
        import difflib

        close = difflib.get_close_matches(id, ids(), n=1)
        hint = f"did you mean {close[0]!r}?" if close else "see regusc.gym.ids()"
        raise ValueError(f"unknown environment id {id!r}: {hint}")
    return gymnasium.make(id, **kwargs)


_register()
