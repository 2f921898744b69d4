"""teacher.tools.ship: the checkpoint into the package with its provenance; the shipped teacher itself."""

from __future__ import annotations

import pytest
from conftest import drive


def _fake_eval(folder, checkpoint, suite="town05_long", ds=80.0):
    import json

    folder.mkdir(parents=True)
    res = {"global_record": {"scores": {"score_composed": ds, "score_route": 100.0, "score_penalty": ds / 100},
                             "scores_std_dev": {"score_composed": 1.0}, "meta": {"infraction_counts": {}, "driven_km": 1.0}},
           "entry_status": "Finished", "extras": {"records": 30},
           "meta": {"agent": "roach", "agent_config": {"checkpoint": str(checkpoint)}, "suite": suite}}
    (folder / "results.json").write_text(json.dumps(res))
    return folder


def test_ship_writes_the_checkpoint_and_its_provenance(tiny_model, tmp_path):
    import json
    import shutil

    from teacher.tools.ship import ship
    from tt_envs.fileio import sha256_file

    _model, _venv, path, _ = tiny_model
    run = tmp_path / "run"
    run.mkdir()
    shutil.copyfile(path, run / "best.zip")
    (run / "wall.json").write_text(json.dumps({"elapsed_s": 123.4}))
    box = {"cpu": "Some CPU", "cores": 16, "gpu": None}
    (run / "run.json").write_text(json.dumps({"sessions": [
        {"command": "thinktwice teacher train", "commit": "abc", "seed": 0},
        {"command": "thinktwice teacher train --resume", "commit": "def", "seed": 0, "machine": box},
        {"command": "thinktwice teacher train --resume", "commit": "def", "seed": 0, "machine": box}]}))
    ev = _fake_eval(tmp_path / "ev", run / "best.zip")
    dest = tmp_path / "pkg" / "roach.zip"
    prov = ship(run, [ev], dest=dest)
    assert dest.is_file() and sha256_file(dest) == prov["sha256"] == sha256_file(path)
    saved = json.loads((tmp_path / "pkg" / "roach.provenance.json").read_text())
    assert saved["training"]["wall_time_s"] == 123.4 and saved["training"]["commits"] == ["abc", "def", "def"]
    # the machines the sessions recorded, once each; the session from before machines were recorded says so
    assert saved["training"]["machines"] == [{"recorded": False}, box]
    assert saved["evaluation"][0]["suite"] == "town05_long" and saved["evaluation"][0]["ds"] == 80.0
    # results of another checkpoint are refused
    other = tmp_path / "other.zip"
    other.write_bytes(b"not the same")
    with pytest.raises(ValueError, match="sha256"):
        ship(run, [_fake_eval(tmp_path / "ev2", other)], dest=tmp_path / "pkg2" / "roach.zip")
    with pytest.raises(FileNotFoundError, match="results.json"):
        ship(run, [tmp_path / "nothing"], dest=tmp_path / "pkg3" / "roach.zip")


def test_packaged_checkpoint_matches_its_provenance_and_drives():
    """The shipped teacher: ≤ 20 MB, sha256 as in its provenance file, evaluated on town05_long, loads
    as the default ``roach`` agent (what ``thinktwice eval --agent roach`` uses) and drives."""
    import json

    from teacher.checkpoint import PACKAGED_CHECKPOINT
    from teacher.tools.ship import MAX_SHIPPED_BYTES, PACKAGED_PROVENANCE
    from tt_envs.fileio import sha256_file
    from tt_agents.registry import load_agent

    assert PACKAGED_CHECKPOINT.is_file() and PACKAGED_PROVENANCE.is_file()
    assert PACKAGED_CHECKPOINT.stat().st_size <= MAX_SHIPPED_BYTES
    prov = json.loads(PACKAGED_PROVENANCE.read_text())
    assert prov["sha256"] == sha256_file(PACKAGED_CHECKPOINT)
    assert prov["training"]["commands"] and prov["training"]["commits"] and prov["training"]["wall_time_s"] > 0
    assert prov["training"]["seed"] is not None
    suites = {r["suite"] for r in prov["evaluation"]}
    assert "town05_long" in suites
    world, _controls = drive(load_agent("roach", None), vehicles=5, ticks=60)
    assert world.ego.speed > 0.5  # the trained teacher drives off on an empty-ish road


def test_ship_is_not_roach_specific(tiny_model, tmp_path):
    import json
    import shutil

    import yaml

    from teacher.tools.ship import ship

    _model, _venv, path, _ = tiny_model
    run = tmp_path / "run"
    run.mkdir()
    shutil.copyfile(path, run / "selected.zip")
    (run / "config.yaml").write_text(yaml.safe_dump({"train": {"seed": 7}}))
    ev = _fake_eval(tmp_path / "ev", run / "selected.zip")
    res = json.loads((ev / "results.json").read_text())
    res["meta"]["agent"] = "tcp"
    (ev / "results.json").write_text(json.dumps(res))
    prov = ship(run, [ev], dest=tmp_path / "pkg" / "tcp.zip", agent="tcp", default_checkpoint=None)
    assert prov["training"]["seed"] == 7 and prov["source"]["checkpoint"] == str(run / "selected.zip")
    assert (tmp_path / "pkg" / "tcp.provenance.json").is_file()
    with pytest.raises(ValueError, match="not 'roach'"):
        ship(run, [ev], dest=tmp_path / "pkg2" / "roach.zip")
