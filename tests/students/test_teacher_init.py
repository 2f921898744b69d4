"""``train.teacher_init`` and the levers of the student recipe that live in TCP's model and control:
teacher-initialised heads, the speed-free measurement encoder, the released blend."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch

from students.registry import config_for
from students.tcp.control import Fusion
from students.teacher_init import frozen_now, load_teacher_layers, teacher_parameters
from teacher.checkpoint import PACKAGED_CHECKPOINT, load_teacher

TINY = {"model": {"backbone_depth": 18, "backbone_width": 8, "norm": "group", "image_embed": 32, "measurement_hidden": 16,
                  "dropout": 0.0, "beta_head": "softplus", "image": {"source_hw": [64, 128], "crop": [0, 0, 64, 128]}},
        "train": {"batch_size": 8, "epochs": 1, "num_workers": 0, "torch_threads": 1, "log_every_steps": 1,
                  "checkpoint_every_steps": 2, "lr": 1e-3, "max_train_batches": 3, "val_fraction": 0.2}}


def tiny_cfg(model: dict | None = None, **train):
    return config_for("tcp", "cpu", {"model": {**TINY["model"], **(model or {})}, "train": {**TINY["train"], **train}})


def _teacher_heads(feature: torch.Tensor):
    pol = load_teacher(PACKAGED_CHECKPOINT).policy
    with torch.no_grad():
        lat_pi, lat_vf = pol.mlp_extractor(feature)
        alpha, beta = pol.action_net(lat_pi)
        return alpha, beta, pol.value_net(lat_vf).squeeze(-1)


@pytest.mark.parametrize("scale", [1.0, 42.6])
def test_loaded_heads_give_the_teachers_outputs_on_the_scaled_teacher_feature(scale):
    """The student's Beta / value heads on f / scale equal the teacher's heads on f."""
    from students.tcp.model import TCP

    torch.manual_seed(0)
    net = TCP(tiny_cfg().model).eval()
    loaded = load_teacher_layers(net, PACKAGED_CHECKPOINT, {"teacher_feature": scale})
    assert len(loaded) == 2 * (3 + 3 + 2 + 2)
    f = torch.relu(torch.randn(5, 256) * 40.0)  # post-ReLU, the teacher feature's size
    alpha, beta, value = _teacher_heads(f)
    with torch.no_grad():
        a, b = net.dist(net.policy_head(f / scale))
        v_traj, v_ctrl = net.value_branch_traj(f / scale).squeeze(1), net.value_branch_ctrl(f / scale).squeeze(1)
    torch.testing.assert_close(a, alpha, rtol=1e-4, atol=1e-4)
    torch.testing.assert_close(b, beta, rtol=1e-4, atol=1e-4)
    torch.testing.assert_close(v_traj, value, rtol=1e-4, atol=1e-4)
    torch.testing.assert_close(v_ctrl, value, rtol=1e-4, atol=1e-4)


def test_teacher_init_needs_the_softplus_head_and_a_teacher():
    from students.tcp.model import TCP

    net = TCP(tiny_cfg({"beta_head": "exp"}).model)
    with pytest.raises(ValueError, match="model.beta_head=softplus"):
        load_teacher_layers(net, PACKAGED_CHECKPOINT)
    with pytest.raises(FileNotFoundError, match="train.teacher_checkpoint"):
        load_teacher_layers(TCP(tiny_cfg().model), "/nonexistent/roach.zip")
    with pytest.raises(ValueError, match="unknown 'sometimes'"):
        frozen_now("sometimes", 0, 0)
    assert frozen_now("frozen", 10**6, 0) and frozen_now("warmup", 4, 5) and not frozen_now("warmup", 5, 5)
    assert not frozen_now("trained", 0, 5) and not frozen_now("off", 0, 5)


@pytest.mark.parametrize("mode,moved", [("frozen", False), ("warmup", True), ("trained", True)])
def test_frozen_heads_keep_the_teachers_weights_through_training(demo, tmp_path, mode, moved):
    """frozen: the teacher's layers end bit-equal to the teacher's after 3 steps while the rest moves;
    warmup of 1 step and trained: they move. config.json names the teacher and its sha256."""
    from students.tcp.model import TCP
    from students.train import train

    cfg = tiny_cfg(teacher_init=mode, teacher_init_warmup_steps=1, weight_decay=0.1)
    train("tcp", cfg, demo, tmp_path / "r", log=lambda m: None)
    doc = json.loads((tmp_path / "r" / "config.json").read_text())
    assert doc["teacher_checkpoint"] == str(PACKAGED_CHECKPOINT) and len(doc["teacher_sha256"]) == 64
    ref = TCP(cfg.model)
    load_teacher_layers(ref, PACKAGED_CHECKPOINT, {"teacher_feature": doc["feature_scale"]})
    sd = torch.load(tmp_path / "r" / "last.pt", weights_only=True)["state_dict"]
    names = {n for n, p in ref.named_parameters() if any(p is q for q in teacher_parameters(ref))}
    ref_sd = ref.state_dict()
    same = [torch.equal(sd[n], ref_sd[n]) for n in sorted(names)]
    assert (not any(same)) if moved else all(same)
    assert not torch.equal(sd["backbone.conv1.weight"], ref_sd["backbone.conv1.weight"])


def test_the_teacher_of_a_combined_collection_is_its_sources_one(tmp_path):
    from students.teacher_init import PACKAGED_CHECKPOINT, teacher_checkpoint_for

    def index(doc: dict) -> Path:
        d = tmp_path / str(len(list(tmp_path.iterdir())))
        d.mkdir()
        (d / "index.json").write_text(json.dumps(doc))
        return d

    assert teacher_checkpoint_for(index({"config": {"checkpoint": "t.zip"}}), None) == Path("t.zip")
    assert teacher_checkpoint_for(index({"config": {"checkpoint": None}}), None) == PACKAGED_CHECKPOINT
    same = index({"config": None, "sources": [{"config": {"checkpoint": "t.zip"}}, {"config": {"checkpoint": "t.zip"}}]})
    assert teacher_checkpoint_for(same, None) == Path("t.zip")
    assert teacher_checkpoint_for(index({"config": None, "sources": [{"config": {}}, {"config": None}]}), None) == PACKAGED_CHECKPOINT
    mixed = index({"config": None, "sources": [{"config": {"checkpoint": "a.zip"}}, {"config": {}}]})
    with pytest.raises(ValueError, match="train.teacher_checkpoint: .* different teachers .*a.zip"):
        teacher_checkpoint_for(mixed, None)
    assert teacher_checkpoint_for(mixed, "b.zip") == Path("b.zip")
    assert teacher_checkpoint_for(tmp_path / "none", None) == PACKAGED_CHECKPOINT


def test_speed_input_off_hides_the_speed_from_the_planner_only():
    from students.tcp.model import TCP

    torch.manual_seed(0)
    net = TCP(tiny_cfg({"speed_input": False}).model).eval()
    img = torch.randint(0, 255, (2, 3, 64, 128), dtype=torch.uint8)
    tp, cmd = torch.tensor([[10.0, 1.0]] * 2), torch.tensor([3, 3])
    with torch.no_grad():
        slow, fast = net(img, torch.tensor([0.0, 0.0]), tp, cmd), net(img, torch.tensor([9.0, 9.0]), tp, cmd)
    for k in slow:
        assert torch.equal(slow[k], fast[k]), k
    torch.manual_seed(0)
    seeing = TCP(tiny_cfg({"speed_input": True}).model).eval()
    with torch.no_grad():
        assert not torch.equal(seeing(img, torch.zeros(2), tp, cmd)["waypoints"], seeing(img, torch.full((2,), 9.0), tp, cmd)["waypoints"])


def test_released_blend_gives_the_pid_0_7_and_the_head_0_7_while_turning():
    """tcp_agent.py: alpha 0.3 to the head; more than 10 of the last 20 ticks (1 s at 20 Hz) with
    |steer| > 0.1 swap the shares. At 10 Hz the window is 10 ticks."""
    cfg = tiny_cfg().control.replace(blend="released")
    f = Fusion(cfg, tick_hz=10.0)
    assert f.steers.maxlen == 10 and f.head_weight() == pytest.approx(0.3)
    head, pid = (0.0, 1.0, 0.0), (0.5, 0.0, 0.0)
    out = f.step(head, pid, 5.0)
    assert out == pytest.approx((0.35, 0.3, 0.0))  # 0.3 * head + 0.7 * pid
    for _ in range(4):
        f.step(head, pid, 5.0)
    assert not f.turning  # 5 of 10 turning: not more than half
    f.step(head, pid, 5.0)
    assert f.turning and f.head_weight() == pytest.approx(0.7)
    assert f.step(head, pid, 5.0) == pytest.approx((0.15, 0.7, 0.0))
    straight = (0.5, 0.0, 0.0)
    for _ in range(6):
        f.step(straight, straight, 5.0)
    assert not f.turning
    paper = Fusion(tiny_cfg().control, tick_hz=10.0)
    assert paper.step(head, pid, 5.0) == pytest.approx((0.25, 0.5, 0.0)) and paper.head_weight() == 0.5
    assert np.isclose(Fusion(cfg, tick_hz=20.0).steers.maxlen, 20)


def _constant_tcp(cfg, alpha_bias: float, beta_bias: float, step_m: float):
    """A TCP whose Beta head gives one acc everywhere and whose waypoints advance ``step_m`` per step."""
    from students.tcp.model import TCP

    net = TCP(cfg.model)
    with torch.no_grad():
        for lin, bias in ((net.dist.alpha, alpha_bias), (net.dist.beta, beta_bias), (net.output_traj[-1], None)):
            lin.weight.zero_()
            if bias is None:
                lin.bias.copy_(torch.tensor([step_m, 0.0]))
            else:
                lin.bias.fill_(bias)
    return net


def test_decision_report_counts_a_student_that_always_goes_and_one_that_always_brakes(demo, tmp_path):
    """A TCP whose Beta head says full throttle and whose waypoints advance 1.5 m per step goes at every
    standing frame (it agrees with every teacher restart and with none of the teacher's stops) and never
    brakes in motion by its head; its PID (desired 3 m/s) brakes exactly where the ego moves faster than
    3 × brake_ratio. The same TCP with the head's Beta flipped brakes at every moving frame."""
    from students.checkpoint import save_model
    from students.data import TCPFrames
    from students.decisions import decision_report

    cfg = tiny_cfg({"beta_head": "exp"}, restart_repeat=1)
    cfg = cfg.replace(train=cfg.train.replace(val_fraction=0.5))
    r = decision_report(save_model(tmp_path / "go.pt", "tcp", cfg, _constant_tcp(cfg, 5.0, 0.0, 1.5)), demo, split="train",
                        brake_acc=0.15)
    assert r["standing_frames"] > 0 and 0 < r["teacher_go"] < r["standing_frames"]
    assert r["head_go_when_teacher_go"] == 1.0 and r["head_stop_when_teacher_stop"] == 0.0
    assert r["waypoints_go_when_teacher_go"] == 1.0 and r["both_go_when_teacher_go"] == 1.0
    assert r["teacher_brakes_moving"] > 0 and r["teacher_goes_moving"] > 0
    assert r["head_brakes_when_teacher_brakes"] == 0.0 and r["head_brakes_when_teacher_goes"] == 0.0
    assert r["head_brake_auc"] == 0.5  # one acc everywhere: every pair ties
    base = TCPFrames(demo, "train", cfg.model.image, val_fraction=0.5).base
    a, b, v = base.column("label_alpha")[:, 0], base.column("label_beta")[:, 0], base.column("speed")
    mean = 2 * a / (a + b) - 1
    fast = v > 3.0 * cfg.control.brake_ratio
    hard, goes = (v >= 1.0) & (mean < -0.15), (v >= 1.0) & (a > b)
    assert r["teacher_brakes_moving"] == hard.sum() and r["teacher_goes_moving"] == goes.sum()
    assert r["waypoints_brake_when_teacher_brakes"] == pytest.approx(fast[hard].mean(), abs=1e-4)
    assert r["waypoints_brake_when_teacher_goes"] == pytest.approx(fast[goes].mean(), abs=1e-4)
    r = decision_report(save_model(tmp_path / "stop.pt", "tcp", cfg, _constant_tcp(cfg, 0.0, 5.0, 1.5)), demo, split="train",
                        brake_acc=0.15)
    assert r["head_brakes_when_teacher_brakes"] == 1.0 and r["head_brakes_when_teacher_goes"] == 1.0
    assert r["either_brakes_when_teacher_brakes"] == 1.0 and r["head_go_when_teacher_go"] == 0.0


def test_thinktwice_pyramid_gives_the_teachers_maps_in_scaled_units():
    """Loaded from the teacher with per-target scales, ThinkTwice's pyramid on the teacher's map 2 / s2
    gives the teacher's maps 3-5 / s_k, and its fc the teacher's feature / s_f up to the state's
    contribution (the columns of the teacher's fc that read the state, absent here: fed zero state
    features, the teacher's fc agrees exactly)."""
    from students.thinktwice.model import ThinkTwice

    cfg = config_for("thinktwice", "cpu").model
    torch.manual_seed(0)
    net = ThinkTwice(cfg).eval()
    scales = {"teacher_map2": 2.0, "teacher_map3": 3.0, "teacher_map4": 5.0, "teacher_map5": 7.0, "teacher_feature": 40.0}
    loaded = load_teacher_layers(net, PACKAGED_CHECKPOINT, scales)
    assert "encoder.pyramid.conv3.weight" in loaded and "coarse.policy.0.weight" in loaded
    fe = load_teacher(PACKAGED_CHECKPOINT).policy.features_extractor
    g = torch.Generator().manual_seed(1)
    m2 = torch.relu(torch.randn(3, 32, 21, 21, generator=g))
    with torch.no_grad():
        t = [m2]
        for conv in fe.convs[3:]:
            t.append(torch.relu(conv(t[-1])))
        feat = fe.fc(torch.cat([t[-1].flatten(1), torch.zeros(3, 256)], 1))
        maps, mine = net.encoder.pyramid(m2 / scales["teacher_map2"])
    for k, (a, b) in enumerate(zip(maps[1:], t[1:]), start=3):
        torch.testing.assert_close(a, b / scales[f"teacher_map{k}"], rtol=1e-4, atol=1e-5)
    torch.testing.assert_close(mine, feat / scales["teacher_feature"], rtol=1e-4, atol=1e-5)


def test_creep_drives_on_after_standing_when_a_branch_asks_for_any_acceleration():
    """control.creep_s (the released ThinkTwice agent's rule): None turns it off; with 1 s at 10 Hz, the
    11th standing tick in a row gets creep_throttle and no brake when the head brakes below 0.95, not
    when both branches brake fully, and a faster tick restarts the count."""
    weak, pid_stop = (0.0, 0.1, 0.3), (0.0, 0.0, 1.0)
    off = Fusion(tiny_cfg().control.replace(creep_s=None), tick_hz=10.0)
    assert all(off.step(weak, pid_stop, 0.0)[0] == 0.0 for _ in range(30))
    assert tiny_cfg().control.creep_s == 1.0  # on by default
    f = Fusion(tiny_cfg().control, tick_hz=10.0)
    outs = [f.step(weak, pid_stop, 0.0) for _ in range(12)]
    assert all(o[0] == 0.0 and o[2] > 0.5 for o in outs[:11])  # ticks 0-10: stood 0..10 ticks, not more than 10
    assert outs[11] == pytest.approx((0.6, 0.05, 0.0)) and f.creeping
    assert f.step((0.0, 0.1, 1.0), pid_stop, 0.0)[2] == pytest.approx(1.0) and not f.creeping  # nobody asks to go
    f.step(weak, pid_stop, 0.6)  # moving: the count restarts
    assert f.step(weak, pid_stop, 0.0)[0] == 0.0 and not f.creeping


def test_brake_auc_is_the_share_of_pairs_the_head_orders_right():
    from students.decisions import _auc

    assert _auc(np.array([-1.0, 0.0]), np.array([0.5, 1.0])) == 1.0
    assert _auc(np.array([0.5]), np.array([-0.5])) == 0.0
    assert _auc(np.array([-1.0, 1.0]), np.array([0.0])) == 0.5
    assert _auc(np.array([0.0, 0.2]), np.array([0.2, 0.4])) == 0.875  # 3 of 4 right, one tie
    assert _auc(np.array([]), np.array([0.0])) is None
