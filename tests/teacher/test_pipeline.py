"""teacher.pipeline: the whole recipe on tiny worlds — the time budget, final.zip, the run's records."""

from __future__ import annotations

import json

import pytest
from conftest import TINY_BEV, TINY_ENV

from teacher.checkpoint import load_model
from teacher.config import TeacherConfig
from teacher.pipeline import train
from teacher.run_dir import RunDir
from tt_envs.config import ConfigError

TINY_RUN = {"bev": TINY_BEV, "env": TINY_ENV, "ppo": {"n_envs": 1, "n_steps": 32, "batch_size": 32},
            "train": {"vec_env": "dummy", "eval_after_bc_iterations": False, "verbose": 0}}


def _over(**sections) -> dict:
    out = {k: dict(v) for k, v in TINY_RUN.items()}
    for k, v in sections.items():
        out[k] = {**out.get(k, {}), **v}
    return out


def test_time_budget_stops_ppo_and_the_run_is_recorded(tmp_path):
    over = _over(ppo={"n_epochs": 1, "n_timesteps": 5000}, bc={"enabled": False},
                 train={"eval_freq": 0, "checkpoint_freq": 16, "time_budget_s": 0.5})
    reports: list[tuple[str, float, float]] = []
    train(overrides=over, out=tmp_path / "run", log=lambda _m: None, progress=lambda *r: reports.append(r))
    run = RunDir(tmp_path / "run")
    m = load_model(run.final)
    assert 0 < m.num_timesteps < 5000  # stopped by the budget, not by n_timesteps
    # the bar follows every PPO step up to where the budget stopped it
    assert {r[0] for r in reports} == {"ppo"} and {r[2] for r in reports} == {5000}
    assert [r[1] for r in reports] == list(range(1, len(reports) + 1)) and reports[-1][1] <= m.num_timesteps
    assert run.read_json(run.wall)["elapsed_s"] >= 0.5
    sessions = run.read_json(run.sessions)["sessions"]
    assert len(sessions) == 1 and sessions[0]["seed"] == 0
    # at most one checkpoint per 16 steps trained, plus one (how many steps fit in the 0.5 s budget
    # depends on the machine)
    ckpts = run.step_checkpoints()
    assert 1 <= len(ckpts) <= m.num_timesteps // 16 + 1 and all(s <= m.num_timesteps for s, _ in ckpts)
    assert run.progress_csv.is_file()
    saved = TeacherConfig.from_dict(run.read_config())  # config.yaml is the config the run trained
    assert saved.ppo.n_timesteps == 5000 and saved.bc.enabled is False and saved.bc.iterations == TeacherConfig().bc.iterations


def test_zero_ppo_timesteps_ships_the_last_dagger_iteration_as_final(tmp_path):
    """With evaluations after the iterations off, the last one is still scored (a real leaderboard run, on
    the 3 short smoke routes) and booked."""
    over = _over(ppo={"n_timesteps": 0}, bc={"iterations": 2, "steps_per_iter": 30, "updates_per_iter": 1,
                                              "first_updates": None, "batch_size": 8, "anneal_updates": 0},
                 train={"eval_suite": "smoke", "eval_benchmarks": None, "eval_workers": 1})
    lines: list[str] = []
    reports: list[tuple[str, float, float]] = []
    train(overrides=over, out=tmp_path / "run", log=lines.append, progress=lambda *r: reports.append(r))
    run = RunDir(tmp_path / "run")
    assert any("[ppo] skipped: n_timesteps is 0" in m for m in lines)
    assert {r[0] for r in reports} == {"bc"} and {r[2] for r in reports} == {60}  # 2 iterations x 30 DAgger ticks
    assert reports[0][1] == 0 and [r[1] for r in reports] == sorted(r[1] for r in reports) and reports[-1][1] == 60
    assert not run.checkpoints.exists()
    assert run.final.read_bytes() == run.bc_iteration(1).read_bytes()
    rows = run.evals_csv.read_text().splitlines()
    assert len(rows) == 2 and rows[1].startswith(f"bc_1,{run.bc_iteration(1)},")  # only the last iteration
    assert run.best.read_bytes() == run.bc_iteration(1).read_bytes() and run.read_json(run.best_json)["tag"] == "bc_1"
    assert (run.eval_dir("bc_1") / "results.json").is_file()
    with pytest.raises(ConfigError, match="n_timesteps: 0 with bc.enabled false"):
        train(overrides=_over(ppo={"n_timesteps": 0}, bc={"enabled": False}), out=tmp_path / "run2", log=lines.append)
    assert not (tmp_path / "run2").exists()  # refused before anything is written
    with pytest.raises(FileExistsError, match="not empty"):
        train(overrides=over, out=tmp_path / "run", log=lines.append)


def test_train_ships_the_anneal_as_final_and_a_config_from_code_is_the_recipe(tmp_path, monkeypatch):
    import teacher.pipeline as pipeline

    scores = {"bc_0": 40.0, "bc_1": 70.0, "bc_anneal": 55.0}
    monkeypatch.setattr(pipeline, "evaluate_checkpoint", lambda ck, cfg, out, agent: {
        "ds": scores[out.name], "rc": 90.0, "is": 0.5, "eval_s": 0.0, "infractions": {}})
    over = _over(ppo={"n_timesteps": 0}, bc={"iterations": 2, "steps_per_iter": 30, "updates_per_iter": 1,
                                              "first_updates": None, "batch_size": 8, "anneal_updates": 2},
                 train={"eval_after_bc_iterations": True})
    train(over, tmp_path / "run", log=lambda _m: None)  # a mapping from code: validated, the rest is the recipe
    run = RunDir(tmp_path / "run")
    assert [r.split(",")[0] for r in run.evals_csv.read_text().splitlines()[1:]] == ["bc_0", "bc_1", "bc_anneal"]
    assert run.best.read_bytes() == run.bc_iteration(1).read_bytes()  # the best by DS, not the last
    assert json.loads(run.bc_state.read_text())["history"][1]["ds"] == 70.0
    assert run.final.read_bytes() == run.bc_anneal.read_bytes()
    assert run.final.read_bytes() != run.bc_iteration(1).read_bytes()
    saved = run.read_config()
    assert saved["bc"]["label_median_ticks"] == 5 and saved["bc"]["brake_weight"] == 3.0  # the recipe's
    assert json.loads(run.bc_state.read_text())["anneal"]["updates"] == 2
    with pytest.raises(ConfigError, match="bc.ema_decay"):
        train({**over, "bc": {**over["bc"], "ema_decay": 0.9}}, tmp_path / "run3", log=lambda _m: None)
