"""Every command that reads a collection checks its episode files against the index's sha256 first
(``tt_data.integrity``): one byte flipped in a compressed field (an RGB chunk) or in an uncompressed one
(a calibration table, which no HDF5 filter guards) is refused with one line naming the file and both
hashes; a row that fails to decode mid-training stops the run with its state saved; a clean collection
passes, and is hashed once per process."""

from __future__ import annotations

import importlib.util
import json
import shutil
import time
from pathlib import Path

import h5py
import pytest

from students.registry import config_for
from students.train import RunFolder, train
from tt_data import integrity
from tt_data.dataset import DemoDataset, split_episodes
from tt_data.episode import ShardError
from tt_data.index import read_index
from tt_data.integrity import IntegrityError
from tt_envs.fileio import sha256_file

#: the tiny TCP of test_tcp_student (its 128 x 64 cameras are the demo collection's)
TINY = {"model": {"backbone_depth": 18, "backbone_width": 8, "norm": "group", "image_embed": 32, "measurement_hidden": 16,
                  "dropout": 0.0, "image": {"source_hw": [64, 128], "crop": [0, 0, 64, 128]}},
        "train": {"batch_size": 8, "epochs": 1, "num_workers": 1, "torch_threads": 1, "log_every_steps": 1,
                  "checkpoint_every_steps": 100, "lr": 1e-3, "val_fraction": 0.2}}


def _copy(demo: Path, dst: Path) -> Path:
    shutil.copytree(demo, dst)
    return dst


def _flip(path: Path, offset: int) -> None:
    with open(path, "rb+") as f:
        f.seek(offset)
        b = f.read(1)
        f.seek(offset)
        f.write(bytes([b[0] ^ 0xFF]))


def _compressed_offset(path: Path, row: int = 1) -> int:
    with h5py.File(path, "r") as h:
        return h["rgb"].id.get_chunk_info(row).byte_offset + 16


def _uncompressed_offset(path: Path) -> int:
    """A byte of a calibration table stored contiguous and unfiltered (nothing but the sha256 guards it)."""
    found: list[int] = []

    def visit(name, obj):
        if isinstance(obj, h5py.Dataset) and obj.chunks is None and obj.compression is None and obj.nbytes >= 8:
            found.append(obj.id.get_offset())

    with h5py.File(path, "r") as h:
        h["calib"].visititems(visit)
    assert found, "no contiguous calibration table"
    return found[0] + 1


@pytest.fixture(params=["compressed", "uncompressed"])
def bad(request, demo, tmp_path) -> tuple[Path, Path]:
    """A copy of the demo collection with one byte flipped in its first episode; (folder, that file)."""
    root = _copy(demo, tmp_path / f"bad_{request.param}")
    f = root / read_index(root)["episodes"][0]["file"]
    _flip(f, _compressed_offset(f) if request.param == "compressed" else _uncompressed_offset(f))
    return root, f


def _cli(argv, capsys) -> tuple[int, str]:
    from tt_cli.main import main

    code = main(argv)
    out = capsys.readouterr()
    return code, out.out + out.err


def test_a_clean_collection_passes_once_per_process(demo):
    integrity.forget()
    size = sum((demo / e["file"]).stat().st_size for e in read_index(demo)["episodes"])
    seen: list[tuple[int, int]] = []
    t0 = time.perf_counter()
    assert integrity.check_collection(demo, progress=lambda d, t: seen.append((d, t))) == size
    dt = time.perf_counter() - t0
    print(f"hashed {size / 2**20:.1f} MiB in {dt:.3f} s")
    assert seen[-1] == (size, size) and len(seen) == len(read_index(demo)["episodes"])
    assert integrity.check_collection(demo) == 0  # remembered: the datasets of a run do not hash again
    assert len(DemoDataset(demo, "all")) == read_index(demo)["frames"]


def test_every_reader_refuses_a_changed_file_naming_it_and_both_hashes(bad, demo, tmp_path, capsys):
    root, f = bad
    want = next(e["sha256"] for e in read_index(root)["episodes"] if e["file"] == f.name)
    got = sha256_file(f)
    with pytest.raises(IntegrityError) as e:
        DemoDataset(root, "all")
    assert str(f) in str(e.value) and want in str(e.value) and got in str(e.value)

    checks = {
        "student train": ["student", "train", "--model", "tcp", "--data", str(root), "--out", str(tmp_path / "run"), "--steps", "1"],
        "data combine": ["data", "combine", str(demo), str(root), "--out", str(tmp_path / "agg")],
        "student layers": ["student", "layers", "students/checkpoints/thinktwice.pt", "--data", str(root)],
        "student decisions": ["student", "decisions", "students/checkpoints/tcp.pt", "--data", str(root)],
    }
    for what, argv in checks.items():
        code, out = _cli(argv, capsys)
        lines = [x for x in out.splitlines() if x.strip()]
        shown = [x for x in lines if x.startswith("checking the data's sha256:")]  # the check's start line, before torch loads
        assert code == 2 and len(lines) - len(shown) == 1 and len(shown) <= 1, (what, out)
        assert f.name in out and want in out and got in out and "thinktwice data verify" in out, (what, out)
    assert not (tmp_path / "run" / "state.pt").exists()
    assert not (tmp_path / "agg").exists() or not any((tmp_path / "agg").iterdir())

    conf = tmp_path / "collect.json"  # the collection's own config: a resume of the same plan
    conf.write_text(json.dumps(read_index(root)["config"]))
    frames = str(read_index(root)["frames"])
    more = {"collect --resume": ["collect", "--out", str(root), "--frames", frames, "--config", str(conf), "--resume"]}
    if importlib.util.find_spec("minari") is not None:
        more["data export-minari"] = ["data", "export-minari", str(root), "thinktwice/bad-v0", "--minari-root", str(tmp_path / "m")]
    for what, argv in more.items():
        code, out = _cli(argv, capsys)
        assert code == 2 and want in out and got in out, (what, out)
    assert f.is_file() and sha256_file(f) == got  # refused, not silently re-collected or deleted


def test_trust_data_skips_the_check(demo, tmp_path, capsys):
    root = _copy(demo, tmp_path / "trusted")
    f = root / read_index(root)["episodes"][0]["file"]
    _flip(f, _uncompressed_offset(f))  # a flip no reader notices: only the hash does
    integrity.forget()
    assert integrity.trust(root) == len(read_index(root)["episodes"])
    assert len(DemoDataset(root, "all")) == read_index(root)["frames"]
    integrity.forget()
    with pytest.raises(IntegrityError):
        DemoDataset(root, "all")


def test_a_row_that_fails_to_decode_mid_training_stops_with_the_state_saved(demo, tmp_path):
    root = _copy(demo, tmp_path / "decay")
    cfg = config_for("tcp", "cpu", TINY)
    train_files, _ = split_episodes([e["file"] for e in read_index(root)["episodes"]], 0.2, 0)
    f = root / train_files[0]
    with h5py.File(f, "r") as h:
        offsets = [h["rgb"].id.get_chunk_info(i).byte_offset for i in range(h["rgb"].shape[0])]
    raw = bytearray(f.read_bytes())
    for off in offsets:  # every RGB chunk of one training episode: the first epoch reads one of them
        raw[off : off + 64] = b"\xff" * 64
    f.write_bytes(bytes(raw))
    with pytest.raises(ShardError) as e:  # trusted: the disk "went bad" after the check
        train("tcp", cfg, root, tmp_path / "run", trust_data=True, log=lambda m: None)
    msg = str(e.value)
    assert "\n" not in msg and f.name in msg and "frame" in msg and "field 'rgb'" in msg and "--resume" in msg
    assert RunFolder(tmp_path / "run").state.is_file()
