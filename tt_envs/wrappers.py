"""Gymnasium wrappers for our environments.

:class:`FlattenSensors`: ``ThinkTwice-Route-v0`` observes its sensors as nested ``Dict`` spaces
(``cameras → front → rgb``, ``lidar → points``), which is how the leaderboard's sensor interface hands
them to an agent. stable-baselines3's ``MultiInputPolicy`` takes a ``Dict`` of ``Box`` / ``Discrete``
spaces only (its ``CombinedExtractor`` warns "Nested observation spaces are not supported" and fails on
them), so this wrapper lifts every leaf to the top level under its path joined by ``_``
(``cameras_front_rgb``, ``lidar_points``): keys SB3 can use as module names. SB3 also needs every
image of a ``Dict`` in one layout (its ``VecTransposeImage`` transposes them all, and refuses one that
is channel-first already), and the BEV is channel-first, so the cameras' ``(H, W, 3)`` RGB becomes
``(3, H, W)`` (a transposed view, not a copy); other leaves pass through unchanged.
"""

from __future__ import annotations

from typing import Any, Iterator

import gymnasium as gym
import numpy as np
from gymnasium import spaces

__all__ = ["FlattenSensors"]


def _leaves(space: spaces.Dict, prefix: str, sep: str) -> Iterator[tuple[str, spaces.Space]]:
    for k, v in space.spaces.items():
        name = f"{prefix}{sep}{k}" if prefix else k
        if isinstance(v, spaces.Dict):
            yield from _leaves(v, name, sep)
        else:
            yield name, v


def _is_hwc_image(space: spaces.Space) -> bool:
    return isinstance(space, spaces.Box) and space.dtype == np.uint8 and len(space.shape) == 3 and space.shape[-1] == 3


def _chw(space: spaces.Box) -> spaces.Box:
    return spaces.Box(np.moveaxis(space.low, -1, 0), np.moveaxis(space.high, -1, 0), dtype=space.dtype)


def _flat(obs: dict[str, Any], prefix: str, sep: str, out: dict[str, Any]) -> dict[str, Any]:
    for k, v in obs.items():
        name = f"{prefix}{sep}{k}" if prefix else k
        if isinstance(v, dict):
            _flat(v, name, sep, out)
        else:
            out[name] = v
    return out


class FlattenSensors(gym.ObservationWrapper):
    """A nested ``Dict`` observation as one flat ``Dict`` (see the module docstring)."""

    def __init__(self, env: gym.Env, sep: str = "_") -> None:
        super().__init__(env)
        if not isinstance(env.observation_space, spaces.Dict):
            raise TypeError(f"FlattenSensors: needs a Dict observation space, got {type(env.observation_space).__name__}")
        self.sep = sep
        leaves = list(_leaves(env.observation_space, "", sep))
        names = [n for n, _ in leaves]
        clash = sorted({n for n in names if names.count(n) > 1})
        if clash:
            raise ValueError(f"FlattenSensors: flattened keys collide: {clash} (choose another sep than {sep!r})")
        top = set(env.observation_space.spaces)
        self._hwc = {n for n, sp in leaves if n not in top and _is_hwc_image(sp)}  # the sensors' images
        self.observation_space = spaces.Dict({n: _chw(sp) if n in self._hwc else sp for n, sp in leaves})

    def observation(self, observation: dict[str, Any]) -> dict[str, Any]:
        flat = _flat(observation, "", self.sep, {})
        for n in self._hwc:
            flat[n] = np.moveaxis(flat[n], -1, 0)
        return flat
