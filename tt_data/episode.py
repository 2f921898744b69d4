"""One episode = one compressed HDF5 file: writing it atomically, reading frames back, LiDAR codec.

Layout of ``ep_XXXXXX.h5``::

    /meas                 (rows,) compound  every small field of :func:`tt_data.schema.frame_fields`
    /rgb, /depth, ...     (rows, ...)       one chunk per frame, Blosc(zstd, shuffle), lossless
    /calib/<camera>/K, cam2ego, lidar2img    float64, stored once per file
    /calib/lidar/cos_az, sin_az, slope, inv_cos, ground16, attenuation, xyz
    attrs["meta"]         JSON: town, route, seed, weather, traffic, driver, drop counts, config, ...

The file is written to a hidden temporary name in the same folder, fsynced and renamed, so a reader
(or ``--resume``) sees the whole episode or none of it: a worker killed mid-episode leaves only a
``.ep_*.tmp`` that the next run removes. Datasets are written without timestamps, so the same frames
give the same bytes (and the same sha256) whatever process wrote them.

Reading: :class:`EpisodeFile` opens lazily (so it survives a fork into DataLoader workers), reads the
whole ``meas`` table once, and reads one frame of a big field per call. Any HDF5 / decompression
error becomes a :class:`ShardError` naming the file, the frame and the field.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import h5py
import hdf5plugin
import numpy as np

from tt_data.schema import CAMERAS, FieldSpec
from tt_envs.fileio import sha256_file

__all__ = ["ShardError", "EpisodeFile", "EpisodeWriter", "write_episode", "sha256_file", "encode_lidar", "decode_lidar", "lidar_tables"]


class ShardError(RuntimeError):
    """A missing, corrupt or truncated episode file; the message names the file, frame and field."""


# --------------------------------------------------------------------------------------------------
# LiDAR codec (see tt_data.schema)
# --------------------------------------------------------------------------------------------------
def lidar_tables(lidar) -> dict[str, np.ndarray]:
    """The per-ray tables of a :class:`tt_envs.sensors.lidar.Lidar` the codec needs (stored per file)."""
    r, s = lidar.rays, lidar.spec
    g = np.where(np.isfinite(r.ground_h), r.ground_h, 0.0).astype(np.float16)
    return {
        "cos_az": np.asarray(r.cos_az, np.float64), "sin_az": np.asarray(r.sin_az, np.float64),
        "slope": np.asarray(r.slope, np.float64), "inv_cos": np.asarray(r.inv_cos, np.float64),
        "ground16": g, "attenuation": np.array(float(s.atmosphere_attenuation_rate)),
        "xyz": np.array([s.x, s.y, s.z], np.float64),
    }


def encode_lidar(points: np.ndarray, count: int, tables: dict[str, np.ndarray]) -> np.ndarray:
    """``(capacity, 4)`` scan + count -> ``(rays,)`` uint16 code (float16 range XOR ground range).

    The ray of each point is recovered from its direction (columns are ``-pi + k 2pi/H`` in azimuth,
    channels a fixed slope each); two points on one ray, or a scan that is not on the grid, raise.
    """
    C, H = len(tables["slope"]), len(tables["cos_az"])
    p = np.asarray(points[: int(count)], np.float64)
    h = np.hypot(p[:, 0], p[:, 1])
    col = np.rint((np.arctan2(p[:, 1], p[:, 0]) + np.pi) * (H / (2.0 * np.pi))).astype(np.int64) % H
    slope = p[:, 2] / np.maximum(h, 1e-9)
    asc = tables["slope"][::-1]  # channel slopes, top channel first -> ascending
    j = np.clip(np.searchsorted(asc, slope), 1, C - 1) if C > 1 else np.zeros(len(slope), np.int64)
    if C > 1:
        j = np.where(np.abs(asc[j - 1] - slope) <= np.abs(asc[j] - slope), j - 1, j)
    ch = C - 1 - j
    idx = ch * H + col
    if len(idx) and np.bincount(idx, minlength=C * H).max() > 1:
        raise ValueError("encode_lidar: two points fall on one ray (scan not on the LiDAR's ray grid, or max_points < rays)")
    h16 = np.zeros(C * H, np.float16)
    h16[idx] = h
    if np.any(h16[idx] == 0):
        raise ValueError("encode_lidar: a return closer than float16's smallest range")
    return h16.view(np.uint16) ^ tables["ground16"].view(np.uint16)


def _ray_table(tables: dict[str, np.ndarray]) -> np.ndarray:
    """(4, rays) float32 per ray: the direction per metre of horizontal range (cos az, sin az, slope)
    and ``-attenuation / cos(elev)`` (intensity = exp(that · h)); cached in ``tables``."""
    t = tables.get("_rays")
    if t is None:
        C, H = len(tables["slope"]), len(tables["cos_az"])
        t = np.empty((4, C * H), np.float32)
        t[0] = np.tile(tables["cos_az"], C)
        t[1] = np.tile(tables["sin_az"], C)
        t[2] = np.repeat(tables["slope"], H)
        t[3] = np.repeat(-float(tables["attenuation"]) * tables["inv_cos"], H)
        tables["_rays"] = t
    return t


def decode_lidar(code: np.ndarray, tables: dict[str, np.ndarray]) -> tuple[np.ndarray, int]:
    """``(rays,)`` code -> ``(rays, 4)`` float32 ``[x, y, z, intensity]`` (sensor frame, ray order,
    rows past ``count`` zero) and ``count``."""
    bits = np.asarray(code, np.uint16) ^ tables["ground16"].view(np.uint16)
    idx = np.flatnonzero(bits)  # ranges are positive: a float16 is 0 iff its bits are
    n = len(idx)
    h = bits[idx].view(np.float16).astype(np.float32)
    r = np.take(_ray_table(tables), idx, axis=1)  # (4, n), each row contiguous (fast multiply / SIMD exp)
    r[:3] *= h
    r[3] = np.exp(r[3] * h)
    out = np.zeros((len(bits), 4), np.float32)
    out[:n] = r.T
    return out, n


# --------------------------------------------------------------------------------------------------
# writing
# --------------------------------------------------------------------------------------------------
def _filter(level: int) -> dict:
    return dict(hdf5plugin.Blosc(cname="zstd", clevel=int(level), shuffle=hdf5plugin.Blosc.SHUFFLE))


class EpisodeWriter:
    """Append frames of one episode to a hidden temporary file; :meth:`finish` renames it into place.

    Frames go to disk as they come (one chunk per frame), so a worker's memory does not grow with
    the episode. :meth:`abort` (or an exception inside a ``with`` block) removes the temporary file.
    """

    def __init__(self, path: str | os.PathLike, fields: list[FieldSpec], level: int = 3, capacity: int = 0) -> None:
        self.path = Path(path)
        self.fields = [f for f in fields if f.codec == "blosc"]
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.tmp = self.path.parent / f".{self.path.name}.{os.getpid()}.tmp"
        self.level = int(level)
        self.rows = 0
        self._h = h5py.File(self.tmp, "w", libver="earliest")
        self.capacity = int(capacity)  # rows allocated up front (no resize per frame); trimmed at finish
        self._ds = {}
        for f in self.fields:
            self._ds[f.name] = self._h.create_dataset(f.name, shape=(self.capacity, *f.shape), maxshape=(None, *f.shape), dtype=f.dtype,
                                   chunks=(1, *f.shape), track_times=False, fletcher32=True, **_filter(self.level))

    def append(self, arrays: dict[str, np.ndarray]) -> None:
        """One frame: every ``blosc`` field, shaped and typed as the schema says (else a ValueError naming it)."""
        for f in self.fields:
            if f.name not in arrays:
                raise ValueError(f"EpisodeWriter: field {f.name!r} missing from the frame")
            a = np.asarray(arrays[f.name])
            if a.shape != f.shape or a.dtype != np.dtype(f.dtype):
                raise ValueError(f"EpisodeWriter: field {f.name!r} is {a.dtype}{a.shape}, schema says {f.dtype}{f.shape}")
        for f in self.fields:
            ds = self._ds[f.name]  # held: an h5py name lookup per field and frame costs more than the write
            if self.rows >= ds.shape[0]:
                ds.resize(self.rows + 1, axis=0)
            ds[self.rows] = arrays[f.name]
        self.rows += 1

    def finish(self, meas: np.ndarray, calibration: dict[str, dict[str, np.ndarray]], meta: dict[str, Any]) -> tuple[str, int]:
        """Write the ``meas`` table, calibration and metadata, fsync, rename; return ``(sha256, bytes)``.

        ``meas`` may be shorter than the frames appended: the file keeps only its first ``len(meas)``."""
        if len(meas) > self.rows:
            raise ValueError(f"EpisodeWriter: meas has {len(meas)} rows, only {self.rows} frames were appended")
        self.rows = len(meas)
        try:
            h = self._h
            for f in self.fields:
                if h[f.name].shape[0] != self.rows:
                    h[f.name].resize(self.rows, axis=0)
            h.attrs["meta"] = json.dumps(meta, sort_keys=True)
            h.create_dataset("meas", data=meas, chunks=(max(1, min(len(meas), 64)),), maxshape=(None,),
                             track_times=False, fletcher32=True, **_filter(self.level))
            g = h.create_group("calib")
            for name in sorted(calibration):
                sub = g.create_group(name)
                for k in sorted(calibration[name]):
                    a = np.asarray(calibration[name][k])
                    kw = _filter(self.level) if a.nbytes > 1024 else {}  # the LiDAR's per-ray tables
                    sub.create_dataset(k, data=a, track_times=False, **kw)
            h.close()
            with open(self.tmp, "rb+") as fh:
                os.fsync(fh.fileno())
            digest = sha256_file(self.tmp)
            size = self.tmp.stat().st_size
            os.replace(self.tmp, self.path)
        except BaseException:
            self.abort()
            raise
        return digest, size

    def abort(self) -> None:
        try:
            self._h.close()
        except Exception:  # noqa: BLE001 - already closed
            pass
        if self.tmp.exists():
            self.tmp.unlink()

    def __enter__(self) -> "EpisodeWriter":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is not None:
            self.abort()


def write_episode(path: str | os.PathLike, fields: list[FieldSpec], meas: np.ndarray, arrays: dict[str, np.ndarray],
                  calibration: dict[str, dict[str, np.ndarray]], meta: dict[str, Any], level: int = 3) -> tuple[str, int]:
    """Write a whole episode at once (``arrays``: ``(rows, *shape)`` per ``blosc`` field); ``(sha256, bytes)``."""
    w = EpisodeWriter(path, fields, level, capacity=len(meas))
    try:
        for i in range(len(meas)):
            w.append({f.name: arrays[f.name][i] for f in w.fields})
        return w.finish(meas, calibration, meta)
    except BaseException:
        w.abort()
        raise


# --------------------------------------------------------------------------------------------------
# reading
# --------------------------------------------------------------------------------------------------
class EpisodeFile:
    """Read access to one episode file (lazy open, fork-safe: reopens in a new process)."""

    def __init__(self, path: str | os.PathLike) -> None:
        self.path = Path(path)
        self._h: h5py.File | None = None
        self._pid = -1
        self._meas: np.ndarray | None = None
        self._calib: dict | None = None
        self._meta: dict | None = None
        self._ds: dict[str, h5py.Dataset] = {}

    def _file(self) -> h5py.File:
        if self._h is None or self._pid != os.getpid():
            self._ds = {}
            try:
                # no chunk cache: a chunk is one frame, a random read never reuses it, and a loader
                # holding thousands of files open would hold thousands of caches
                self._h = h5py.File(self.path, "r", rdcc_nbytes=0)
            except FileNotFoundError:
                raise ShardError(f"{self.path}: episode file missing") from None
            except OSError as e:
                raise ShardError(f"{self.path}: cannot open episode file (corrupt or truncated?): {e}") from None
            self._pid = os.getpid()
        return self._h

    def close(self) -> None:
        if self._h is not None and self._pid == os.getpid():
            self._h.close()
        self._h = None

    def __getstate__(self) -> dict:  # never pickle an open HDF5 handle
        return {"path": self.path, "_h": None, "_pid": -1, "_meas": self._meas, "_calib": self._calib, "_meta": self._meta,
                "_ds": {}}

    def dataset(self, field: str) -> h5py.Dataset:
        """The HDF5 dataset of ``field`` (looked up once per open: a lookup costs ~0.2 ms)."""
        h = self._file()
        ds = self._ds.get(field)
        if ds is None:
            try:
                ds = self._ds[field] = h[field]
            except (KeyError, OSError, ValueError) as e:
                raise self._err("-", field, e) from None
        return ds

    def _err(self, frame: Any, field: str, e: Exception) -> ShardError:
        return ShardError(f"{self.path}: frame {frame}: field {field!r}: cannot read ({type(e).__name__}: {e})")

    @property
    def meta(self) -> dict:
        if self._meta is None:
            try:
                self._meta = json.loads(self._file().attrs["meta"])
            except (KeyError, OSError, ValueError) as e:
                raise ShardError(f"{self.path}: episode metadata unreadable: {e}") from None
        return self._meta

    @property
    def meas(self) -> np.ndarray:
        if self._meas is None:
            try:
                self._meas = self._file()["meas"][:]
            except (KeyError, OSError, ValueError) as e:
                raise self._err("all", "meas", e) from None
        return self._meas

    @property
    def rows(self) -> int:
        return len(self.meas)

    @property
    def calibration(self) -> dict[str, dict[str, np.ndarray]]:
        if self._calib is None:
            try:
                g = self._file()["calib"]
                self._calib = {name: {k: g[name][k][()] for k in g[name]} for name in g}
            except (KeyError, OSError, ValueError) as e:
                raise self._err("-", "calib", e) from None
        return self._calib

    def read(self, field: str, frame: int | slice) -> np.ndarray:
        """One frame (or a slice of frames) of a big field."""
        ds = self.dataset(field)
        try:
            return ds[frame]
        except (KeyError, OSError, ValueError, RuntimeError) as e:
            raise self._err(frame, field, e) from None

    def lidar(self, frame: int) -> tuple[np.ndarray, int]:
        return decode_lidar(self.read("lidar", frame), self.calibration["lidar"])

    def cameras(self) -> tuple[str, ...]:
        return tuple(c for c in CAMERAS if c in self.calibration)

    def check(self, fields: list[str] | None = None) -> None:
        """Decode every frame of every dataset (``data verify --deep``); raises :class:`ShardError`."""
        h = self._file()
        names = fields or [k for k in h.keys() if isinstance(h[k], h5py.Dataset)]
        for name in names:
            ds = h[name]
            for i in range(0, ds.shape[0], ds.chunks[0] if ds.chunks else 1):
                try:
                    ds[i : i + (ds.chunks[0] if ds.chunks else 1)]
                except (OSError, ValueError, RuntimeError) as e:
                    raise self._err(i, name, e) from None
