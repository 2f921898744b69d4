"""The one door from ``tt_data`` to the teacher package: load the checkpoint, render its BEV, run it.

Everything ``tt_data`` needs from ``teacher`` goes through this module (the teacher's own module
layout may change; only this file follows it). Outputs are plain numpy.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from teacher.checkpoint import PACKAGED_CHECKPOINT, load_teacher
from tt_data.schema import MAP_LEVELS

__all__ = ["DEFAULT_CHECKPOINT", "TeacherIO", "load"]

#: the shipped teacher, the default driver and labeller
DEFAULT_CHECKPOINT = PACKAGED_CHECKPOINT


@dataclass
class TeacherIO:
    """A loaded teacher (its BEV renderers, one per town, live on the shared :class:`~teacher.checkpoint.Teacher`)."""

    teacher: Any
    path: str
    _traced: Any = field(default=None, init=False, repr=False)

    @property
    def bev_shape(self) -> tuple[int, int, int]:
        return tuple(self.teacher.bev_spec.shape)

    def bev_layout(self) -> dict:
        """Size, resolution and ego row of the teacher's BEV (stored per episode, to draw it)."""
        b = self.teacher.bev_spec.bev_config()
        return {"size_px": int(b.size_px), "pixels_per_meter": float(b.pixels_per_meter),
                "ego_from_bottom_px": int(b.ego_from_bottom_px)}

    def bev_and_state(self, world) -> tuple[np.ndarray, np.ndarray]:
        """The teacher's BEV (15, S, S) uint8 and 6-d state of the world's current tick."""
        return self.teacher.observe(world)

    def outputs(self, bev: np.ndarray, state: np.ndarray) -> dict[str, np.ndarray]:
        """Teacher outputs for one frame: ``action`` (2,) — the Beta mode —, ``value`` (), ``alpha`` /
        ``beta`` (2,), ``feature`` (256,) and ``map2`` … ``map5`` (the distilled conv maps).

        The per-tick path of the driver (it runs at 10 Hz, so its cost is the collection's): the
        policy's ``forward_all`` on exactly the input :func:`teacher.policy.export_features` builds for
        one frame, traced once with :func:`torch.jit.trace` and frozen, which removes the Python cost of
        ~36 module calls per tick (2.2 → 1.7 ms on one core). Tracing is safe here: the Beta mode is
        branch-free (``torch.where``) and the policy is fixed while collecting. :meth:`outputs_reference`
        is ``export_features`` itself; the tests check the two agree.
        """
        import torch as th

        pol = self.teacher.policy
        with th.inference_mode():
            b = th.from_numpy(np.ascontiguousarray(bev))[None].to(pol.device).float() / 255.0
            s = th.from_numpy(np.asarray(state, np.float32))[None].to(pol.device)
            if self._traced is None:
                self._traced = _trace(pol, b, s)
            out = self._traced(b, s)
        res = {k: out[i][0].cpu().numpy() for i, k in enumerate(_OUT_KEYS)}
        for i, k in enumerate(MAP_LEVELS):
            res[f"map{k}"] = out[len(_OUT_KEYS) + i][0].cpu().numpy()
        return res

    def outputs_reference(self, bev: np.ndarray, state: np.ndarray) -> dict[str, np.ndarray]:
        """:meth:`outputs` through the teacher's public :func:`teacher.policy.export_features`."""
        from teacher.policy import export_features

        out = export_features(self.teacher.policy, bev, state, deterministic=True)
        res = {k: np.asarray(out[k]) for k in ("action", "value", "alpha", "beta", "feature")}
        for k in MAP_LEVELS:
            res[f"map{k}"] = np.asarray(out["maps"][k])
        return res

    def betas(self, bev: np.ndarray, state: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The Beta ``alpha`` / ``beta`` (N, 2) of (acc, steer) for a batch of frames: ``bev`` (N, 15, S, S)
        uint8, ``state`` (N, 6) (offline re-labelling, e.g. :mod:`tt_data.ablate`)."""
        from teacher.policy import export_features

        out = export_features(self.teacher.policy, bev, state, deterministic=True)
        return np.asarray(out["alpha"]), np.asarray(out["beta"])

    def map_shapes(self) -> dict[int, tuple[int, int, int]]:
        shape = self.bev_shape
        out = self.outputs(np.zeros(shape, np.uint8), np.zeros(6, np.float32))
        return {k: tuple(out[f"map{k}"].shape) for k in MAP_LEVELS}


_OUT_KEYS = ("action", "value", "alpha", "beta", "feature")


def _trace(pol, bev, state):
    """``pol.forward_all`` (deterministic) as a frozen TorchScript function returning a flat tuple."""
    import torch as th

    class _Flat(th.nn.Module):
        def __init__(self) -> None:
            super().__init__()
            self.pol = pol

        def forward(self, b: th.Tensor, s: th.Tensor):
            o = self.pol.forward_all(b, s, deterministic=True)
            return tuple(o[k] for k in _OUT_KEYS) + tuple(o["maps"][k] for k in MAP_LEVELS)

    # torch 2.13 deprecates torch.jit (trace, freeze) in favour of torch.compile / torch.export. Every
    # collection's teacher labels were computed through this frozen trace, and a collection is
    # re-created bit for bit from its seed; another compiler changes the float path and so the labels.
    # The move waits for a collection that is made anew anyway; until then its deprecation
    # warnings (trace, trace_method, freeze) are silenced here, by message, and nowhere else.
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=r"`torch\.jit\.(trace|trace_method|freeze)` is deprecated", category=DeprecationWarning)
        return th.jit.freeze(th.jit.trace(_Flat().eval(), (bev, state), check_trace=False))


def load(path: str | Path | None = None, torch_threads: int = 1) -> TeacherIO:
    """The teacher of ``path`` (None: the shipped ``teacher/checkpoints/roach.zip``), cached per process."""
    p = Path(path) if path else DEFAULT_CHECKPOINT
    if not p.is_file():
        raise FileNotFoundError(f"teacher checkpoint {p} does not exist")
    key = (str(p.resolve()), p.stat().st_mtime_ns)
    if key not in _CACHE:
        _CACHE[key] = TeacherIO(load_teacher(p, torch_threads=torch_threads), str(p))
    return _CACHE[key]


_CACHE: dict[tuple, TeacherIO] = {}
