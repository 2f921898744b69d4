"""teacher.tools.select: re-scoring the top checkpoints (leaderboard runs faked), the weight average."""

from __future__ import annotations

from pathlib import Path

import pytest
import torch as th


def test_select_rescores_the_top_checkpoints_and_ship_takes_the_winner(tiny_model, tmp_path, monkeypatch):
    import csv
    import json
    import shutil

    import teacher.tools.select as select_mod
    from teacher.tools.select import select_checkpoint

    _m, _v, path, _b = tiny_model
    run = tmp_path / "run"
    (run / "bc").mkdir(parents=True)
    cks = {}
    for tag in ("bc_0", "bc_1", "bc_2"):
        cks[tag] = run / "bc" / f"{tag}.zip"
        shutil.copyfile(path, cks[tag])
    cks["bc_3"] = run / "bc" / "gone.zip"  # pruned: skipped
    with (run / "evals.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=["tag", "checkpoint", "ds", "rc", "is"])
        w.writeheader()
        for tag, ds in (("bc_0", 20.0), ("bc_1", 70.0), ("bc_2", 60.0), ("bc_3", 90.0)):
            w.writerow({"tag": tag, "checkpoint": str(cks[tag]), "ds": ds, "rc": 100.0, "is": ds / 100})
    long_ds = {"bc_1": 35.0, "bc_2": 55.0, "bc_0": 99.0}  # bc_0 is not in the top 2 by validation DS
    calls = []

    def fake_run_suite(agent, suite, *, out, **kw):
        tag = Path(out).name
        calls.append((agent.name, suite, tag))
        ds = long_ds[tag]
        return {"global_record": {"scores": {"score_composed": ds, "score_route": 100.0, "score_penalty": ds / 100},
                                  "meta": {"infraction_counts": {}}}}

    monkeypatch.setattr(select_mod, "run_suite", fake_run_suite)
    doc = select_checkpoint(run, top=2)
    assert calls == [("roach", "teacher_val_long", "bc_1"), ("roach", "teacher_val_long", "bc_2")]
    assert doc["selected"] == "bc_2" and doc["skipped_missing"] == ["bc_3"]
    assert json.loads((run / "selection.json").read_text())["checkpoint"] == str(cks["bc_2"])
    assert (run / "selected.zip").read_bytes() == cks["bc_2"].read_bytes()
    with pytest.raises(ValueError, match="top"):
        select_checkpoint(run, top=0)
    # with the weight average of the last 2 DAgger iterations as one more candidate
    for k in (0, 1):
        shutil.copyfile(path, run / "bc" / f"iter_{k}.zip")
    (run / "bc" / "state.json").write_text(json.dumps({"done_iterations": 2}))
    long_ds["bc_avg_0_1"] = 80.0
    from typer.testing import CliRunner

    from teacher.cli import teacher_app

    res = CliRunner().invoke(teacher_app, ["select", str(run), "--top", "1", "--average-last", "2"])
    assert res.exit_code == 0, res.output
    assert "selected bc_avg_0_1" in res.output and "(validation DS -)" in res.output
    doc = json.loads((run / "selection.json").read_text())
    assert [c["tag"] for c in doc["candidates"]] == ["bc_1", "bc_avg_0_1"] and doc["selected"] == "bc_avg_0_1"
    assert doc["candidates"][1]["val_ds"] is None and (run / "bc" / "avg_0_1.zip").is_file()
    with pytest.raises(ValueError, match="average_last"):
        select_checkpoint(run, average_last=3)
    # the anneal is a candidate even below the top by validation DS
    shutil.copyfile(path, run / "bc" / "anneal.zip")
    long_ds["bc_anneal"] = 90.0
    doc = select_checkpoint(run, top=1)
    assert [c["tag"] for c in doc["candidates"]] == ["bc_1", "bc_anneal"] and doc["selected"] == "bc_anneal"
    assert doc["checkpoint"] == str(run / "bc" / "anneal.zip") and doc["candidates"][1]["val_ds"] is None


def test_average_checkpoints_is_the_mean_of_the_policy_weights(tiny_model, tmp_path):
    from teacher.checkpoint import load_model, load_teacher
    from teacher.tools.select import average_checkpoints

    model, _v, path, _b = tiny_model
    a = load_model(path)
    with th.no_grad():
        for p in a.policy.parameters():
            p.add_(1.0)
    a.save(tmp_path / "a.zip")
    avg = load_teacher(average_checkpoints([path, tmp_path / "a.zip"], tmp_path / "avg.zip")).policy
    for (name, p0), p1 in zip(model.policy.state_dict().items(), avg.state_dict().values()):
        assert th.allclose(p1, p0 + 0.5, atol=1e-6), name
    assert load_teacher(tmp_path / "avg.zip").bev_spec == load_teacher(path).bev_spec  # teacher_meta kept
