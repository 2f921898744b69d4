"""The student framework and TCP (issue: student training framework and the TCP baseline)."""

from __future__ import annotations

import csv
import json
import socket
from pathlib import Path

import h5py
import numpy as np
import pytest
import torch

from students.registry import config_for
from students.losses import beta_kl, masked_mean
from students.common import PIDController, WaypointPID
from students.tcp.control import fuse
from tt_envs.config import ConfigError

#: a tiny TCP on the tiny collection's 128 x 64 cameras (the 256-d feature is the teacher's)
TINY = {"model": {"backbone_depth": 18, "backbone_width": 8, "norm": "group", "image_embed": 32, "measurement_hidden": 16,
                  "dropout": 0.0, "image": {"source_hw": [64, 128], "crop": [0, 0, 64, 128]}},
        "train": {"batch_size": 8, "epochs": 2, "num_workers": 0, "torch_threads": 1, "log_every_steps": 1,
                  "checkpoint_every_steps": 2, "lr": 1e-3, "max_train_batches": 3, "val_fraction": 0.2}}


def tiny_cfg(**train):
    return config_for("tcp", "cpu", {**TINY, "train": {**TINY["train"], **train}})


def _batch(demo: Path, n: int, cfg=None) -> dict[str, torch.Tensor]:
    from students.data import TCPFrames

    ds = TCPFrames(demo, "all", (cfg or tiny_cfg()).model.image)
    return torch.utils.data.default_collate([ds[i] for i in range(n)])


# --- losses -------------------------------------------------------------------------------------
def test_beta_kl_equals_torch_distributions():
    g = torch.Generator().manual_seed(0)
    a1, b1, a2, b2 = (torch.rand(64, generator=g) * 50 + 0.05 for _ in range(4))
    ref = torch.distributions.kl_divergence(torch.distributions.Beta(a1, b1), torch.distributions.Beta(a2, b2))
    torch.testing.assert_close(beta_kl(a1, b1, a2, b2), ref, rtol=1e-4, atol=1e-4)
    assert float(beta_kl(a1, b1, a1, b1).abs().max()) < 1e-4  # KL(p||p) = 0


def test_masked_mean_ignores_masked_nan_and_counts_only_valid():
    x = torch.tensor([[1.0, float("inf")], [3.0, float("nan")]], requires_grad=True)
    m = torch.tensor([[True, False], [True, False]])
    v = masked_mean(x, m)
    assert float(v.detach()) == 2.0
    v.backward()
    assert torch.isfinite(x.grad).all() and x.grad[0, 1] == 0


def test_tcp_loss_terms_on_hand_made_tensors():
    from students.tcp.loss import tcp_loss

    w = tiny_cfg().loss
    N = 2
    alpha, beta = torch.full((N, 2), 2.0), torch.full((N, 2), 3.0)
    pred = {"alpha": alpha, "beta": beta, "speed": torch.tensor([1.0, 3.0]), "value_traj": torch.tensor([1.0, 1.0]),
            "value_ctrl": torch.tensor([0.0, 0.0]), "feature_traj": torch.zeros(N, 256), "feature_ctrl": torch.ones(N, 256),
            "future_alpha": torch.full((N, 3, 2), 2.0), "future_beta": torch.full((N, 3, 2), 3.0),
            "future_feature": torch.zeros(N, 3, 256), "waypoints": torch.ones(N, 4, 2)}
    valid = torch.tensor([[True, True, False, False], [True, True, True, True]])
    batch = {"label_alpha": alpha, "label_beta": beta, "speed": torch.tensor([2.0, 2.0]), "teacher_value": torch.tensor([1.0, 1.0]),
             "teacher_feature": torch.ones(N, 256), "future_valid": valid, "future_label_valid": valid,
             "future_label_alpha": torch.where(valid[..., None], torch.full((N, 4, 2), 2.0), torch.zeros(N, 4, 2)),
             "future_label_beta": torch.where(valid[..., None], torch.full((N, 4, 2), 3.0), torch.zeros(N, 4, 2)),
             "future_teacher_feature": torch.full((N, 4, 256), 2.0), "waypoints": torch.zeros(N, 4, 2)}
    total, t = tcp_loss(pred, batch, w)
    assert t["action"] == pytest.approx(0.0, abs=1e-6) and t["future_action"] == pytest.approx(0.0, abs=1e-6)
    assert t["speed"] == pytest.approx(1.0 * 0.05)  # |1-2|, |3-2|
    assert t["value"] == pytest.approx((0.0 + 1.0) * 0.001)  # traj exact, ctrl off by 1
    assert t["feature"] == pytest.approx((1.0 + 0.0) * 0.05)
    assert t["future_feature"] == pytest.approx(4.0 * 0.05)  # (0-2)² on every valid step
    assert t["waypoint"] == pytest.approx(1.0)  # |1-0| on valid steps only
    assert float(total) == pytest.approx(sum(t.values()), rel=1e-6)
    # a recovery view (row 0): its future teacher labels leave the future terms, its waypoints stay a label
    batch["future_label_valid"] = valid & torch.tensor([[False], [True]])
    batch["future_teacher_feature"][0] = 100.0
    batch["future_label_alpha"][0] = 50.0
    pred["waypoints"][0] = 3.0
    _, t2 = tcp_loss(pred, batch, w)
    assert t2["future_feature"] == pytest.approx(4.0 * 0.05) and t2["future_action"] == pytest.approx(0.0, abs=1e-6)
    assert t2["waypoint"] == pytest.approx((2 * 2 * 3.0 + 4 * 2 * 1.0) / 12)  # row 0's 2 valid steps count


# --- control ------------------------------------------------------------------------------------
def test_pid_controller_is_tcps():
    pid = PIDController(1.0, 0.5, 0.2, n=4)
    assert pid.step(1.0) == pytest.approx(1.0 + 0.5 * 0.25 + 0.2 * 1.0)  # window [0, 0, 0, 1]
    assert pid.step(1.0) == pytest.approx(1.0 + 0.5 * 0.5 + 0.0)


def test_waypoint_pid_on_synthetic_trajectories():
    cfg = tiny_cfg().control
    straight = np.array([[2.0, 0.0], [4.0, 0.0], [6.0, 0.0], [8.0, 0.0]])  # 4 m/s
    th, st, br, dbg = WaypointPID(cfg).step(straight, 0.0, np.array([20.0, 0.0]))
    assert dbg["desired_speed"] == pytest.approx(4.0) and th > 0 and st == pytest.approx(0.0) and br == 0.0
    # 0.25 m/s of speed error at most: kp 5 x 0.25 + ki 0.5 x 0.25/40 -> clipped to max_throttle 0.75
    assert th == pytest.approx(min(5.0 * 0.25 + 0.5 * 0.25 / 40 + 1.0 * 0.25, cfg.max_throttle))
    right = np.array([[2.0, 0.2], [3.8, 0.9], [5.2, 2.2], [6.0, 3.8]])
    _, st, _, _ = WaypointPID(cfg).step(right, 3.0, np.array([5.0, 6.0]))
    assert st > 0.1  # positive steer = to the right (CARLA)
    _, st, _, _ = WaypointPID(cfg).step(right * [1, -1], 3.0, np.array([5.0, -6.0]))
    assert st < -0.1
    _, _, br, dbg = WaypointPID(cfg).step(np.array([[0.05, 0], [0.1, 0], [0.15, 0], [0.2, 0]]), 0.0, np.array([20.0, 0.0]))
    assert br == 1.0 and dbg["desired_speed"] < cfg.brake_speed
    th, _, br, _ = WaypointPID(cfg).step(straight, 6.0, np.array([20.0, 0.0]))  # 6 / 4 > 1.1
    assert br == 1.0 and th == 0.0


def test_fuse_mixes_head_and_pid_half_and_half():
    cfg = tiny_cfg().control
    assert fuse((0.6, 0.2, 0.0), (0.4, 0.0, 0.0), cfg) == pytest.approx((0.5, 0.1, 0.0))
    th, _, br = fuse((0.0, 0.0, 1.0), (0.0, 0.0, 1.0), cfg)
    assert br == 1.0 and th == 0.0
    assert fuse((1.0, 0.0, 0.0), (1.0, 0.0, 0.0), cfg)[0] == cfg.max_throttle


# --- model --------------------------------------------------------------------------------------
@pytest.mark.parametrize("preset,depth,hw", [("cpu", 18, (128, 256)), ("paper", 34, (192, 384))])
def test_preset_shapes(preset, depth, hw):
    from students.tcp.model import TCP

    cfg = config_for("tcp", preset)
    assert cfg.model.backbone_depth == depth and cfg.model.image.out_hw == hw
    net = TCP(cfg.model).eval()
    assert len(net.backbone.layer3) == {18: 2, 34: 6}[depth]
    with torch.no_grad():
        o = net(torch.zeros(2, 3, *hw, dtype=torch.uint8), torch.zeros(2), torch.zeros(2, 2), torch.zeros(2, dtype=torch.long))
    assert o["waypoints"].shape == (2, 4, 2) and o["alpha"].shape == (2, 2) and o["feature_ctrl"].shape == (2, 256)
    assert o["future_alpha"].shape == (2, 3, 2) and o["future_feature"].shape == (2, 3, 256) and o["speed"].shape == (2,)
    assert (o["alpha"] > 0).all() and (o["beta"] > 0).all()


def test_tiny_model_overfits_64_frames_and_every_head_gets_gradient(demo):
    """Gradients reach every parameter, and 64 frames are memorised: every term falls at least 10x,
    except the 256-d feature terms (now and future). Those heads end in a ReLU, as TCP's do, and on 64
    near-identical frames the output units that start negative for all of them get no gradient: after
    700 steps the current feature term fell 230 -> 34 and the future one 91 -> 9.5. So those must fall
    4x and the total (which they dominate) 5x."""
    from students.tcp.loss import tcp_loss
    from students.tcp.model import TCP

    FEATURE_TERMS = ("feature", "future_feature")
    cfg = tiny_cfg()
    cfg = cfg.replace(model=cfg.model.replace(image_embed=128))
    b = _batch(demo, 64, cfg)
    torch.manual_seed(0)
    torch.set_num_threads(1)
    net = TCP(cfg.model).train()
    opt = torch.optim.Adam(net.parameters(), lr=2e-3)

    def done(t0, t):
        return all(t[k] < t0[k] / (4 if k in FEATURE_TERMS else 10) for k in t0) and sum(t.values()) < sum(t0.values()) / 5

    first = terms = None
    for step in range(700):
        total, terms = tcp_loss(net(b["image"], b["speed"], b["target_point"], b["command"]), b, cfg.loss)
        opt.zero_grad()
        total.backward()
        if step == 0:
            first = terms
            dead = [n for n, p in net.named_parameters() if p.grad is None or float(p.grad.abs().sum()) == 0.0]
            assert not dead, f"no gradient reaches {dead[:5]}"
        elif done(first, terms):
            break
        opt.step()
    slow = {k: (round(first[k], 4), round(terms[k], 4)) for k in first if not terms[k] < first[k] / (4 if k in FEATURE_TERMS else 10)}
    assert done(first, terms), (step, round(sum(first.values()), 2), round(sum(terms.values()), 2), slow)


def test_save_load_gives_identical_outputs_and_actions(demo, tmp_path):
    from students.checkpoint import load_model, save_model
    from students.tcp.model import TCP

    cfg = tiny_cfg()
    torch.manual_seed(1)
    net = TCP(cfg.model).eval()
    p = save_model(tmp_path / "m.pt", "tcp", cfg, net)
    name, cfg2, net2, _ = load_model(p, expect="tcp")
    assert name == "tcp" and cfg2 == cfg
    b = _batch(demo, 4)
    with torch.no_grad():
        o1 = net(b["image"], b["speed"], b["target_point"], b["command"])
        o2 = net2(b["image"], b["speed"], b["target_point"], b["command"])
    for k in o1:
        assert torch.equal(o1[k], o2[k]), k
    with pytest.raises(ValueError, match="not 'thinktwice'"):
        load_model(p, expect="thinktwice")
    (tmp_path / "junk.pt").write_bytes(b"not torch")
    with pytest.raises(ValueError, match="not a readable student checkpoint"):
        load_model(tmp_path / "junk.pt")


# --- training -----------------------------------------------------------------------------------
def test_restart_frames_are_repeated_brake_frames_masked_and_features_scaled_by_the_training_rms(demo):
    from students.data import TCPFrames, restart_mask
    from tt_data.dataset import brake_mask
    from students.train import EpochSampler, epoch_pool, frames_for
    from students.distributed import DistInfo

    cfg = tiny_cfg(restart_repeat=3)
    tr, va, facts = frames_for("tcp", cfg.replace(loss=cfg.loss.replace(feature_norm="rms")), demo)
    base = tr.base
    # the masks, item by item: standing and the acc label's mean above 0; moving (>= 1 m/s) and its mean
    # (2 alpha / (alpha + beta) - 1) below -0.15
    want, want_brake = [], []
    for i in range(len(base)):
        ep, row = base.locate(i)
        m = next(e for e in base.episodes if e.path == ep).meas[row]
        a, b = float(m["label_alpha"][0]), float(m["label_beta"][0])
        want.append(m["speed"] < 0.5 and a > b)
        want_brake.append(m["speed"] >= 1.0 and 2 * a / (a + b) - 1 < -0.15)
    mask, brakes = restart_mask(base, 0.5), brake_mask(base, 1.0, 0.15)
    assert mask.tolist() == want and mask.any()
    assert brakes.tolist() == want_brake and brakes.any() and not (mask & brakes).any()
    pool = epoch_pool(tr, cfg.train)
    counts = np.bincount(pool, minlength=len(tr))
    assert (counts == np.where(mask, 3, 1)).all()
    info = DistInfo(rank=0, world=1, local_rank=0, device="cpu")
    s = list(EpochSampler(pool, 4, 0, 0, 0, info))
    assert len(s) == len(pool) // 4 * 4 and s == list(EpochSampler(pool, 4, 0, 0, 0, info))
    # the scale: RMS of the training split's teacher features, applied to both splits
    f = np.concatenate([np.asarray(e.read("teacher_feature", slice(None)), np.float64)[e.meas["keep"]] for e in base.episodes])
    assert facts["feature_scale"] == pytest.approx(float(np.sqrt((f**2).mean())), rel=1e-9)
    raw = TCPFrames(demo, "train", cfg.model.image, val_fraction=cfg.train.val_fraction)
    assert torch.allclose(tr[0]["teacher_feature"], raw[0]["teacher_feature"] / facts["feature_scale"])
    assert va.feature_scale == tr.feature_scale



def test_resume_equals_an_uninterrupted_run(demo, tmp_path):
    from students.train import train

    cfg = tiny_cfg()
    cfg = cfg.replace(model=cfg.model.replace(dropout=0.5))  # dropout draws from the saved RNG
    reports: list[tuple[int, int, float, str]] = []
    train("tcp", cfg, demo, tmp_path / "a", log=lambda m: None, progress=lambda *r: reports.append(r))
    # one report before the first step and one per step, in samples (steps x batch), with the run's one samples/s figure
    assert [r[0] for r in reports] == [8 * k for k in range(0, 7)] and {r[1] for r in reports} == {48}
    assert reports[-1][3].startswith("step 6/6  epoch 2/2")
    log = list(csv.DictReader((tmp_path / "a" / "train_log.csv").open()))
    metrics = list(csv.DictReader((tmp_path / "a" / "metrics.csv").open()))
    assert float(log[2]["samples_per_s"]) == pytest.approx(reports[3][2], rel=1e-3)  # step 3: the end of epoch 1
    assert float(metrics[0]["samples_per_s"]) == pytest.approx(reports[3][2], rel=0.25)  # the same figure, measured at the epoch's end
    assert float(metrics[0]["wall_val_s"]) >= 0.0
    train("tcp", cfg, demo, tmp_path / "b", session_steps=4, log=lambda m: None)  # stops mid-epoch 2
    assert not (tmp_path / "b" / "metrics.csv").read_text().count("\n2,")
    train("tcp", cfg, demo, tmp_path / "b", resume=True, log=lambda m: None)
    a = torch.load(tmp_path / "a" / "last.pt", weights_only=True)["state_dict"]
    b = torch.load(tmp_path / "b" / "last.pt", weights_only=True)["state_dict"]
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)
    ma = (tmp_path / "a" / "metrics.csv").read_text().splitlines()
    mb = (tmp_path / "b" / "metrics.csv").read_text().splitlines()
    cols = ma[0].split(",")
    same = [i for i, c in enumerate(cols) if c in ("epoch", "step", "lr") or c.startswith(("train_", "val_"))]
    assert len(ma) == len(mb) == 3 and [[r.split(",")[i] for i in same] for r in ma] == [[r.split(",")[i] for i in same] for r in mb]
    assert (tmp_path / "a" / "best.pt").is_file() and any((tmp_path / "a" / "tb").iterdir())
    with pytest.raises(ValueError, match="already holds a run"):
        train("tcp", cfg, demo, tmp_path / "a", log=lambda m: None)
    with pytest.raises(ValueError, match="train.lr cannot change on resume"):
        train("tcp", cfg, demo, tmp_path / "a", resume=True, resume_overrides={"train": {"lr": 1.0}}, log=lambda m: None)


def test_resume_takes_a_set_equal_to_the_stored_value_and_refuses_a_differing_one_outside_the_list():
    from students.train import ResumeError, resume_config
    from tt_envs.config import parse_set_options

    stored = tiny_cfg(epochs=1)
    # the run's own --set options, as the shell gives them: ints for floats, lists for tuples, a quoted "off"
    same = parse_set_options(["train.epochs=1", "train.lr=0.001", "train.wall_budget_s=7200", 'train.teacher_init="off"',
                              "model.image.crop=[0,0,64,128]", "model.image.source_hw=[64,128]", "loss.feature_norm=rms",
                              "loss.action=1", "control.turn_n=40"])
    assert resume_config(stored, same) == stored and resume_config(stored, {}) == stored
    for sets, key, was, gave in ((["loss.feature_norm=none"], "loss.feature_norm", "'rms'", "'none'"),
                                 (["train.lr=0.01"], "train.lr", "0.001", "0.01"),
                                 (["model.image.crop=[0,0,64,96]"], "model.image.crop", "[0, 0, 64, 128]", "[0, 0, 64, 96]")):
        with pytest.raises(ResumeError) as e:
            resume_config(stored, parse_set_options(sets + ["train.epochs=1"]))
        assert str(e.value).startswith(f"--resume: {key} cannot change on resume (the run has {was}, --set gave {gave}; "
                                       "only train.closed_loop_every, train.closed_loop_suite, train.wall_budget_s, ")
    with pytest.raises(ResumeError, match=r"loss.feature_norm cannot .*; train.epochs differ too;"):
        resume_config(stored, parse_set_options(["loss.feature_norm=none", "train.epochs=3"]))
    # a differing train key of the list is applied, nothing else moves
    new = resume_config(stored, parse_set_options(["train.wall_budget_s=60", "train.num_workers=0", "loss.feature_norm=rms"]))
    assert new.train.wall_budget_s == 60.0 and new == stored.replace(train=stored.train.replace(wall_budget_s=60.0))
    with pytest.raises(ConfigError, match="loss.feature_norm"):
        resume_config(stored, parse_set_options(["loss.feature_norm=bogus"]))
    with pytest.raises(ConfigError, match="unknown key"):
        resume_config(stored, parse_set_options(["loss.bogus=1"]))


def test_the_original_command_with_resume_appended_continues_the_run(demo, tmp_path, capsys):
    from tt_cli.main import main

    run = tmp_path / "run"
    sets = ["model.backbone_depth=18", "model.backbone_width=8", "model.norm=group", "model.image_embed=32",
            "model.measurement_hidden=16", "model.dropout=0.0", "model.image.source_hw=[64,128]", "model.image.crop=[0,0,64,128]",
            "train.batch_size=8", "train.epochs=3", "train.num_workers=0", "train.torch_threads=1", "train.log_every_steps=1",
            'train.teacher_init="off"', "train.val_fraction=0.2", "loss.feature_norm=rms"]
    cmd = ["student", "train", "--model", "tcp", "--data", str(demo), "--out", str(run), "--trust-data"]
    for x in sets:
        cmd += ["--set", x]

    def step() -> int:
        return int(torch.load(run / "state.pt", map_location="cpu", weights_only=False)["progress"]["step"])

    assert main(cmd + ["--steps", "2"]) == 0
    stored = (run / "config.json").read_text()
    capsys.readouterr()
    assert main(cmd + ["--resume", "--steps", "1"]) == 0, capsys.readouterr().err
    assert step() == 3 and (run / "config.json").read_text() == stored
    assert "stopped after --steps 1 at step 3 " in capsys.readouterr().out
    for extra, msg in ((["--set", "loss.feature_norm=none"], "loss.feature_norm cannot change on resume (the run has 'rms', "
                        "--set gave 'none'; only train.closed_loop_every"),
                       (["--set", "train.lr=0.01"], "train.lr cannot change on resume (the run has 0.0003, --set gave 0.01;")):
        assert main(cmd + extra + ["--resume", "--steps", "1"]) == 2
        assert msg in " ".join(capsys.readouterr().err.split())
    assert step() == 3
    # a differing key of the list is applied: a spent wall budget stops the session after one step
    assert main(cmd + ["--set", "train.wall_budget_s=1e-9", "--resume"]) == 0
    assert "stopped at the wall budget (train.wall_budget_s = 1e-09) at step 4 " in capsys.readouterr().out
    assert step() == 4 and (run / "config.json").read_text() == stored


def test_init_from_starts_at_the_checkpoints_weights_and_refuses_another_model_config(demo, tmp_path):
    from students.train import train

    train("tcp", tiny_cfg(epochs=1), demo, tmp_path / "a", log=lambda m: None)
    start = tmp_path / "a" / "last.pt"
    # a learning rate too small to move a float32 weight: the run ends where it started
    train("tcp", tiny_cfg(epochs=1, lr=1e-30, weight_decay=0.0, init_from=str(start)), demo, tmp_path / "b", log=lambda m: None)
    train("tcp", tiny_cfg(epochs=1, lr=1e-30, weight_decay=0.0), demo, tmp_path / "c", log=lambda m: None)
    a, b, c = (torch.load(tmp_path / r / "last.pt", weights_only=True)["state_dict"] for r in "abc")
    params = [k for k in a if "running_" not in k and "num_batches" not in k]
    assert all(torch.equal(a[k], b[k]) for k in params)
    assert not all(torch.equal(a[k], c[k]) for k in params)
    doc = json.loads((tmp_path / "b" / "config.json").read_text())
    assert doc["config"]["train"]["init_from"] == str(start) and len(doc["init_from_sha256"]) == 64
    other = tiny_cfg(epochs=1, init_from=str(start))
    other = other.replace(model=other.model.replace(dropout=0.5))
    with pytest.raises(ValueError, match="differing keys: model.dropout"):
        train("tcp", other, demo, tmp_path / "d", log=lambda m: None)
    assert not (tmp_path / "d").exists()  # refused before the run folder is written
    # the copycat switch feeds the same layer a zero speed: a fine-tune from a speed-fed student loads
    copycat = tiny_cfg(epochs=1, lr=1e-30, weight_decay=0.0, init_from=str(start))
    copycat = copycat.replace(model=copycat.model.replace(speed_input=False))
    train("tcp", copycat, demo, tmp_path / "f", log=lambda m: None)
    f = torch.load(tmp_path / "f" / "last.pt", weights_only=True)["state_dict"]
    assert all(torch.equal(a[k], f[k]) for k in params)
    with pytest.raises(FileNotFoundError, match="train.init_from"):
        train("tcp", tiny_cfg(init_from=str(tmp_path / "none.pt")), demo, tmp_path / "e", log=lambda m: None)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_two_ddp_processes_give_the_first_step_gradients_of_one(demo, tmp_path):
    import torch.multiprocessing as mp

    from students.distributed import DistInfo
    from students.gradcheck import first_step_gradients, worker

    cfg = tiny_cfg()
    batch = _batch(demo, 8)
    torch.save(batch, tmp_path / "batch.pt")
    one = first_step_gradients("tcp", cfg.as_dict(), batch, DistInfo())
    mp.spawn(worker, args=(2, _free_port(), "tcp", cfg.as_dict(), str(tmp_path / "batch.pt"), str(tmp_path / "g.pt")), nprocs=2)
    two = torch.load(tmp_path / "g.pt")
    assert one.keys() == two.keys()
    for k in one:
        torch.testing.assert_close(two[k], one[k], rtol=1e-4, atol=1e-6, msg=k)


# --- bad input ----------------------------------------------------------------------------------
def test_bad_input_gives_clear_errors(demo, tmp_path):
    import shutil

    from students.train import train

    with pytest.raises(ConfigError, match="train.epoch"):
        config_for("tcp", "cpu", {"train": {"epoch": 3}})
    with pytest.raises(ValueError, match="preset: 'huge'"):
        config_for("tcp", "huge")
    with pytest.raises(ValueError, match="model: unknown 'nope'"):
        config_for("nope", "cpu")
    with pytest.raises(FileNotFoundError, match="nowhere"):
        train("tcp", tiny_cfg(), tmp_path / "nowhere", tmp_path / "r1", log=lambda m: None)
    with pytest.raises(ValueError, match="source_hw"):  # the cpu preset expects 384 x 192 cameras
        train("tcp", config_for("tcp", "cpu"), demo, tmp_path / "r2", log=lambda m: None)
    broken = tmp_path / "broken"
    shutil.copytree(demo, broken)
    for f in sorted(broken.glob("*.h5")):
        with h5py.File(f, "r+") as h:
            del h["teacher_feature"]
    with pytest.raises(ValueError, match="'teacher_feature' missing"):
        train("tcp", tiny_cfg(), broken, tmp_path / "r3", trust_data=True, log=lambda m: None)  # edited: past the sha256 check
    with pytest.raises(ValueError, match="--resume"):
        train("tcp", tiny_cfg(), demo, tmp_path / "r4", resume=True, log=lambda m: None)


def test_cli_train_curves_and_bad_set_key(demo, tmp_path):
    from tt_cli.main import main

    run = tmp_path / "run"
    sets = []
    for sect, d in TINY.items():
        for k, v in d.items():
            if isinstance(v, dict):
                sets += [f"--set={sect}.{k}.{kk}={list(vv) if isinstance(vv, (list, tuple)) else vv}" for kk, vv in v.items()]
            else:
                sets.append(f"--set={sect}.{k}={v}")
    assert main(["student", "train", "--data", str(demo), "--out", str(run), *sets, "--set", "train.epochs=1"]) == 0
    assert (run / "best.pt").is_file() and (run / "metrics.csv").is_file()
    assert main(["student", "curves", str(run), "--out", str(tmp_path / "c.png")]) == 0
    assert (tmp_path / "c.png").stat().st_size > 1000
    assert main(["student", "curves", str(run)]) == 0  # default: into the run folder, never the current one
    assert (run / "curves.png").stat().st_size > 1000 and not (Path.cwd() / "curves.png").exists()
    assert main(["student", "train", "--data", str(demo), "--out", str(tmp_path / "x"), "--set", "train.nope=1"]) == 2
    assert not (tmp_path / "x").exists()


# --- the agent ----------------------------------------------------------------------------------
def test_tcp_is_a_drop_in_leaderboard_agent(tmp_path):
    from students.checkpoint import save_model
    from students.tcp.model import TCP
    from tt_agents.registry import agent_factory, load_agent
    from tt_leaderboard.agent import validate_sensors
    from tt_leaderboard.runner import run_suite

    cfg = tiny_cfg()
    torch.manual_seed(0)
    p = save_model(tmp_path / "tcp.pt", "tcp", cfg, TCP(cfg.model))
    agent = load_agent("tcp", {"checkpoint": str(p)})
    assert not agent.privileged
    specs = validate_sensors(agent.sensors(), privileged=False, supervision=False)
    cam = next(s for s in specs if s["type"] == "sensor.camera.rgb")
    assert (cam["x"], cam["z"], cam["fov"], cam["height"], cam["width"]) == (1.5, 2.5, 150.0, 64, 128)
    res = run_suite(agent_factory("tcp", {"checkpoint": str(p)}), "smoke", shard=(0, 3))
    recs = res["_checkpoint"]["records"]
    assert len(recs) == 1 and recs[0]["status"] and "score_composed" in recs[0]["scores"]
    assert res["meta"]["agent"] == "tcp"
    with pytest.raises(FileNotFoundError, match="missing.pt does not exist"):
        load_agent("tcp", {"checkpoint": str(tmp_path / "missing.pt")})


def test_tcp_augmentation_is_deterministic_per_epoch_and_leaves_val_alone(demo):
    """train.augment=tcp: the same (seed, epoch, item) gives the same image, another epoch another one;
    about 1 - 0.84^5 of the images change (5 of TCP's ops visibly change a frame, each at p 0.16); the
    val split and augment=off give the raw crop."""
    from students.data import TCPFrames, tcp_frames

    cfg = tiny_cfg(augment="tcp")
    tr, va, _ = tcp_frames(cfg, demo)
    raw = TCPFrames(demo, "train", cfg.model.image, val_fraction=cfg.train.val_fraction)
    n = min(len(tr), 40)
    first = [tr[i]["image"] for i in range(n)]
    assert all(torch.equal(first[i], tr[i]["image"]) for i in range(n))
    changed = sum(not torch.equal(first[i], raw[i]["image"]) for i in range(n)) / n
    assert 0.35 < changed < 0.9
    tr.set_epoch(1)
    assert sum(not torch.equal(first[i], tr[i]["image"]) for i in range(n)) > n // 3
    assert va.augment == "off" and torch.equal(va[0]["image"], TCPFrames(demo, "val", cfg.model.image, val_fraction=cfg.train.val_fraction)[0]["image"])
