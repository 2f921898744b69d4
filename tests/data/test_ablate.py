"""``thinktwice data ablate``: the BEV groups, the shares on a tiny collection, the CLI's errors."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from test_data_collect import tiny  # tests/data is on sys.path (pytest's rootdir-less prepend import)
from tt_data.ablate import BEV_GROUPS, ablate, format_ablation
from tt_data.cli import data_app
from tt_data.collect import collect
from tt_data.dataset import DemoDataset, brake_mask, go_mask
from tt_data.teacher_io import load


@pytest.fixture(scope="module")
def demo(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("ablate")
    collect(tiny(frames=60, episode_frames=24, traffic_scale=(0.6, 1.0)), out)
    return out


def test_the_groups_partition_the_fifteen_channels():
    parts = [BEV_GROUPS[g] for g in ("road", "route", "lanes", "vehicles", "pedestrians", "lights+stops")]
    assert sorted(sum(parts, [])) == list(range(15))
    assert BEV_GROUPS["vehicles"] == [3, 4, 5, 6] and BEV_GROUPS["lights+stops"] == [11, 12, 13, 14]
    assert BEV_GROUPS["hazards"] == list(range(3, 15)) and BEV_GROUPS["none"] == []


def test_shares_on_a_tiny_collection(demo, tmp_path):
    # every moving frame counts: the tiny collection holds few hard brakes
    doc = ablate(demo, go_frames=0, min_speed=0.0, brake_acc=0.0)
    ds = DemoDataset(demo, "all", fields=(), future_fields=())
    hard, go = brake_mask(ds, 0.0, 0.0), go_mask(ds, 0.0)
    assert doc["hard"]["n"] == hard.sum() > 0 and doc["go"]["n"] == go.sum() > 0
    # nothing zeroed: the teacher gives its own labels back; only the emergency-brake labels are not its own
    eb = ds.column("emergency_brake")[hard]
    a, b = ds.column("teacher_alpha")[hard, 0], ds.column("teacher_beta")[hard, 0]
    assert doc["hard"]["none"] == pytest.approx(float((eb & (2 * a / (a + b) - 1 >= 0.0)).mean()), abs=1e-4)
    assert doc["go"]["none"] == 0.0
    # one group by hand: the lights zeroed on the hard brakes, through the teacher's batch call
    items = np.flatnonzero(hard)
    with_bev = DemoDataset(demo, "all", fields=("bev",), future_fields=())
    bev = np.stack([with_bev[int(i)]["bev"].numpy() for i in items])
    bev[:, 11:15] = 0
    al, be = load().betas(bev, ds.column("teacher_state")[items])
    released = 2 * al[:, 0] / (al[:, 0] + be[:, 0]) - 1 >= 0.0
    assert doc["hard"]["lights+stops"] == pytest.approx(float(released.mean()), abs=1e-4) and released.any()
    assert all(0.0 <= doc[k][g] <= 1.0 for k in ("hard", "go") for g in BEV_GROUPS)
    assert "hard_learner_critical" not in doc  # the teacher drove every frame
    table = format_ablation(doc)
    assert table.splitlines()[0].startswith("zeroed") and len(table.splitlines()) == len(BEV_GROUPS) + 2
    # the CLI at its defaults (moving at 1 m/s, brakes below -0.3): a subset of those brakes, 50 go frames drawn
    r = CliRunner().invoke(data_app, ["ablate", str(demo), "--go-frames", "50", "--out", str(tmp_path / "a.json")])
    assert r.exit_code == 0, r.output
    got = json.loads((tmp_path / "a.json").read_text())
    assert got["go"]["n"] == 50 and 0 < got["hard"]["n"] <= doc["hard"]["n"] and set(BEV_GROUPS) <= set(got["hard"])
    assert "lights+stops" in r.output


def test_bad_input_is_named(demo):
    r = CliRunner().invoke(data_app, ["ablate", str(demo), "--split", "test"])
    assert r.exit_code != 0 and "split" in r.output
    with pytest.raises(ValueError, match="go_frames: -1"):
        ablate(demo, go_frames=-1)
