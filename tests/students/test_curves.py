"""``student curves``: an empty panel says why it is empty (issue 45), and the PNG goes into the run folder."""

from __future__ import annotations

from pathlib import Path

import pytest


def _write(path: Path, header: str, rows: list[str]) -> None:
    path.write_text("\n".join([header, *rows]) + "\n")


def _panel_texts(run: Path, monkeypatch) -> tuple[Path, list[list[str]]]:
    """Run :func:`students.tools.curves` on ``run``; the PNG and the texts written on each panel."""
    from students import tools

    figures = []
    close = tools.plt.close
    monkeypatch.setattr(tools.plt, "close", lambda fig: (figures.append(fig), close(fig)))
    png = tools.curves(run)
    return png, [[t.get_text() for t in ax.texts] for ax in figures[0].axes]


def test_one_logged_step_and_no_epoch_each_say_why_their_panel_is_empty(tmp_path, monkeypatch):
    _write(tmp_path / "train_log.csv", "step,loss", ["1,2.5"])
    png, texts = _panel_texts(tmp_path, monkeypatch)
    assert texts == [["1 logged step (a row every train.log_every_steps)"], ["no finished epoch yet"]]
    assert png == tmp_path / "curves.png" and png.stat().st_size > 1000


@pytest.mark.parametrize("steps, epochs, train_text", [(0, 1, ["0 logged steps (a row every train.log_every_steps)"]), (3, 1, [])])
def test_panels_with_their_data_say_nothing(steps, epochs, train_text, tmp_path, monkeypatch):
    _write(tmp_path / "train_log.csv", "step,loss", [f"{s + 1},{2.0 / (s + 1)}" for s in range(steps)])
    _write(tmp_path / "metrics.csv", "epoch,train_loss,val_loss", [f"{e},1.0,1.2" for e in range(epochs)])
    _, texts = _panel_texts(tmp_path, monkeypatch)
    assert texts == [train_text, []]
