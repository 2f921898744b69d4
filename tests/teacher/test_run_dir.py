"""teacher.run_dir: the paths of a run folder and its step checkpoints."""

from __future__ import annotations

from teacher.run_dir import RunDir


def test_run_dir_names_every_file_and_orders_step_checkpoints(tmp_path):
    rd = RunDir(tmp_path, name="tcp")
    assert rd.config == tmp_path / "config.yaml" and rd.bc_state == tmp_path / "bc" / "state.json"
    assert rd.bc_iteration(3) == tmp_path / "bc" / "iter_3.zip" and rd.bc_data(3) == tmp_path / "bc" / "data_3.npz"
    assert rd.bc_anneal == tmp_path / "bc" / "anneal.zip" and rd.bc_average(2, 4) == tmp_path / "bc" / "avg_2_4.zip"
    assert rd.checkpoint(500) == tmp_path / "checkpoints" / "tcp_500_steps.zip"
    assert rd.eval_checkpoint(500) == tmp_path / "evals" / "tcp_500_steps.zip"
    assert [p.name for p in (rd.best, rd.best_json, rd.selected, rd.selection_json, rd.final, rd.evals_csv)] == [
        "best.zip", "best.json", "selected.zip", "selection.json", "final.zip", "evals.csv"]
    assert rd.latest_checkpoint() is None and rd.read_json(rd.wall) is None and rd.read_config() is None
    rd.checkpoints.mkdir(parents=True)
    for steps in (900, 1000, 80):
        rd.checkpoint(steps).write_bytes(b"x")
    (rd.checkpoints / "roach_5000_steps.zip").write_bytes(b"x")  # another agent's name: not ours
    assert [s for s, _ in rd.step_checkpoints()] == [80, 900, 1000] and rd.latest_checkpoint() == rd.checkpoint(1000)
    rd.write_json(rd.wall, {"elapsed_s": 1.5})
    rd.write_config({"train": {"seed": 2}})
    assert rd.read_json(rd.wall) == {"elapsed_s": 1.5} and rd.read_config() == {"train": {"seed": 2}}
