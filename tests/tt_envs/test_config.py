"""The one config mechanism (tt_envs.config.ConfigModel) and the atomic writes (tt_envs.fileio)."""

from __future__ import annotations

import json
import os

import pytest
from pydantic import Field

from tt_envs.config import ConfigError, ConfigModel, deep_update
from tt_envs.fileio import atomic_write_bytes, atomic_write_json


class _Demo(ConfigModel):
    vehicles: int = Field(3, ge=0)
    speed: float = 6.0
    lengths: tuple[float, float] = (1.0, 2.0)


def test_defaults_overrides_and_plain_dict():
    c = _Demo.from_dict(None)
    assert (c.vehicles, c.speed, c.lengths) == (3, 6.0, (1.0, 2.0))
    d = _Demo.from_dict({"vehicles": 5}, speed=4.5)
    assert d.as_dict() == {"vehicles": 5, "speed": 4.5, "lengths": [1.0, 2.0]}
    assert _Demo.from_dict(d) == d and d.replace(vehicles=0).vehicles == 0 and d.vehicles == 5


@pytest.mark.parametrize(
    "given, message",
    [({"vehicels": 1}, r"_Demo.vehicels: unknown key \(got 1\)"),
     ({"vehicles": -1}, r"_Demo.vehicles: Input should be greater than or equal to 0 \(got -1\)"),
     ({"speed": "fast"}, r"_Demo.speed: .* \(got 'fast'\)"),
     ("a string", r"_Demo: expected a mapping, got str")],
)
def test_errors_name_the_model_field_and_value(given, message):
    with pytest.raises(ConfigError, match=message):
        _Demo.from_dict(given)


def test_assignment_is_validated():
    c = _Demo()
    with pytest.raises(ValueError, match="vehicles"):
        c.vehicles = -2


def test_deep_update_merges_nested_mappings():
    assert deep_update({"a": {"b": 1, "c": 2}, "d": 3}, {"a": {"b": 9}, "e": 4}) == {"a": {"b": 9, "c": 2}, "d": 3, "e": 4}


def test_atomic_write_leaves_the_old_file_on_failure(tmp_path, monkeypatch):
    p = atomic_write_json(tmp_path / "sub" / "x.json", {"k": 1})
    assert json.loads(p.read_text()) == {"k": 1} and oct(p.stat().st_mode & 0o777) != "0o600"

    def boom(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(OSError, match="disk full"):
        atomic_write_bytes(p, b"torn")
    assert json.loads(p.read_text()) == {"k": 1}
    assert [f.name for f in p.parent.iterdir()] == ["x.json"]  # no temporary file left behind


def test_csv_log_rows_keep_their_columns_when_a_row_brings_a_new_one(tmp_path):
    import csv

    from tt_envs.fileio import append_csv_row

    p = tmp_path / "metrics.csv"
    append_csv_row(p, {"epoch": 1, "loss": 2.5})
    append_csv_row(p, {"loss": 2.0, "epoch": 2})  # another key order: by name, not position
    append_csv_row(p, {"epoch": 3, "loss": 1.5, "wall_val_s": 4.0})  # newer code adds a column
    append_csv_row(p, {"epoch": 4})  # a missing cell is empty
    rows = list(csv.DictReader(p.open()))
    assert [(r["epoch"], r["loss"], r["wall_val_s"]) for r in rows] == [("1", "2.5", ""), ("2", "2.0", ""), ("3", "1.5", "4.0"),
                                                                         ("4", "", "")]
