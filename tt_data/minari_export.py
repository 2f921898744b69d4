"""``data export-minari DATA NAME``: the collection as a Minari dataset (optional extra ``[minari]``).

What is kept: per episode, its kept frames (the drop rules only ever drop an episode's tail) as a
trajectory at 2 Hz: observations ``speed`` (1,), ``velocity`` (2,), ``target_point`` (2,), ``command``
(Discrete 6), ``gnss`` (3,), ``imu`` (7,) and, with ``with_bev``, the teacher ``bev`` (15, S, S) uint8;
actions = the executed ``(throttle, steer, brake)`` of each frame. The final observation is the first
dropped frame when there is one, else the last kept frame repeated. ``terminations`` is True at the
end of an episode that ended in a collision, a red light or route completion, ``truncations`` otherwise.
Rewards are 0: demonstrations carry no reward.

What is dropped: cameras, depth, semantics, LiDAR, the teacher outputs and labels (α/β, value,
feature, maps), waypoints and other futures, and the dropped frames — for those, read the HDF5
files with :class:`tt_data.dataset.DemoDataset`. Minari loads the result offline with
``minari.load_dataset(NAME)`` (same ``MINARI_DATASETS_PATH``).
"""

from __future__ import annotations

import os
import warnings
from contextlib import contextmanager
from pathlib import Path

import numpy as np
from gymnasium import spaces

from tt_data.episode import EpisodeFile
from tt_data.index import read_index
from tt_data.integrity import check_episodes

__all__ = ["export_minari", "MEAS_OBS"]

MEAS_OBS = {"speed": (1,), "velocity": (2,), "target_point": (2,), "gnss": (3,), "imu": (7,)}
TERMINAL_ENDS = ("collision", "red_light", "completed")


@contextmanager
def _datasets_root(root: Path | None):
    old = os.environ.get("MINARI_DATASETS_PATH")
    if root is not None:
        os.environ["MINARI_DATASETS_PATH"] = str(root)
    try:
        yield
    finally:
        if root is not None:
            if old is None:
                os.environ.pop("MINARI_DATASETS_PATH", None)
            else:
                os.environ["MINARI_DATASETS_PATH"] = old


def export_minari(data: str | Path, name: str, *, with_bev: bool = False, root: str | Path | None = None) -> Path:
    """Write the Minari dataset ``name`` from the collection ``data``; return its folder."""
    try:
        import minari
        from minari.data_collector import EpisodeBuffer
    except ImportError:
        raise ImportError("export-minari: minari is not installed (pip install 'thinktwice-gym[minari]')") from None
    data = Path(data)
    doc = read_index(data)
    if doc is None:
        raise FileNotFoundError(f"{data}: no index.json (not a collection folder)")
    check_episodes(data, doc["episodes"])  # before any row becomes part of a dataset
    f32 = np.float32
    obs_spaces = {k: spaces.Box(-np.inf, np.inf, shape, np.float64 if k == "gnss" else f32) for k, shape in MEAS_OBS.items()}
    obs_spaces["command"] = spaces.Discrete(6)
    buffers = []
    bev_shape = None
    for e in doc["episodes"]:
        ep = EpisodeFile(data / e["file"])
        m = ep.meas
        k = int(m["keep"].sum())
        if k == 0:
            continue
        if not m["keep"][:k].all():
            raise ValueError(f"{ep.path}: kept frames are not a prefix of the episode")
        rows = list(range(k)) + [k if k < len(m) else k - 1]
        obs = {name: np.asarray(m[name][rows]).reshape(len(rows), *shape).astype(obs_spaces[name].dtype)
               for name, shape in MEAS_OBS.items()}
        obs["command"] = m["command"][rows].astype(np.int64)
        if with_bev:
            obs["bev"] = np.stack([ep.read("bev", r) for r in rows])
            bev_shape = obs["bev"].shape[1:]
        term = e["end"] in TERMINAL_ENDS
        buffers.append(EpisodeBuffer(
            id=len(buffers), seed=int(e.get("episode", 0)), observations=obs, actions=m["control"][:k].astype(f32),
            rewards=[0.0] * k, terminations=[False] * (k - 1) + [term], truncations=[False] * (k - 1) + [not term]))
        ep.close()
    if not buffers:
        raise ValueError(f"{data}: no kept frames to export")
    if with_bev:
        obs_spaces["bev"] = spaces.Box(0, 255, bev_shape, np.uint8)
    with _datasets_root(Path(root) if root is not None else None), warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # "no env spec / eval_env": by design, there is no env to recover
        ds = minari.create_dataset_from_buffers(
            name, buffers, action_space=spaces.Box(np.array([0, -1, 0], f32), np.array([1, 1, 1], f32), dtype=f32),
            observation_space=spaces.Dict(obs_spaces), algorithm_name=f"thinktwice collect ({', '.join(doc['drivers'])})",
            description=(f"thinktwice-gym demonstrations: {doc['frames']} frames at 2 Hz in {len(buffers)} episodes, towns "
                         f"{', '.join(doc['towns'])}; observations = measurements{' + BEV' if with_bev else ''}, actions = "
                         "executed (throttle, steer, brake); rewards 0. Teacher labels, cameras and LiDAR stay in the HDF5 files."),
            code_permalink=f"git:{doc.get('git_commit', 'unknown')}")
        from minari.storage.datasets_root_dir import get_dataset_path

        path = get_dataset_path(ds.spec.dataset_id) if hasattr(ds, "spec") else get_dataset_path(name)
    return Path(path)
