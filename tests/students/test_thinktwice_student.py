"""The ThinkTwice student (issue: LSS + LiDAR encoder, pyramid distillation, Look / Predict / Refine,
the ``thinktwice`` agent). The geometry and the deformable attention have their own test modules."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch

from students.config import ThinkTwiceControlConfig
from students.registry import config_for

torch.set_num_threads(1)

#: a tiny ThinkTwice on the tiny collection's 128 x 64 cameras (labels at 1/8 = the depth head's stride)
TINY = {"model": {"source_hw": [64, 128], "image_scale": 1.0, "backbone_depth": 18, "backbone_width": 8, "norm": "group",
                  "depth_stride": 8, "depth_bins": 8, "context_channels": 8, "lidar_cells": 21, "lidar_channels": 8,
                  "lidar_max_points": 256, "measurement_hidden": 16, "head_hidden": 32, "decoder_layers": 2, "look_embed": 16,
                  "look_heads": 2, "look_levels": 2, "look_points": 2, "look_heights": [0.0, 2.0, 2], "refine_hidden": 32},
        "train": {"batch_size": 4, "epochs": 1, "num_workers": 0, "torch_threads": 1, "log_every_steps": 1,
                  "checkpoint_every_steps": 2, "lr": 1e-3, "max_train_batches": 2, "val_fraction": 0.2, "closed_loop_every": 0}}


def tiny_cfg(**model):
    return config_for("thinktwice", "cpu", {**TINY, "model": {**TINY["model"], **model}})


def _batch(demo: Path, n: int, cfg=None, start: int = 0) -> dict[str, torch.Tensor]:
    from students.thinktwice.data import ThinkTwiceFrames

    ds = ThinkTwiceFrames(demo, "all", (cfg or tiny_cfg()).model)
    return torch.utils.data.default_collate([ds[i] for i in range(start, start + n)])


def _net(cfg, seed: int = 0):
    """A fresh model whose coarse waypoints start 2, 4, 6, 8 m ahead: at the untrained ~0 they sit
    inside the car, behind every camera, and the first Look layer would see nothing."""
    from students.thinktwice.model import ThinkTwice

    torch.manual_seed(seed)
    net = ThinkTwice(cfg.model)
    with torch.no_grad():
        net.coarse.output_traj[-1].bias.copy_(torch.tensor([2.0, 0.0, 4.0, 0.0, 6.0, 0.0, 8.0, 0.0]))
    return net


# --- data -------------------------------------------------------------------------------------
def test_frames_give_both_frames_scaled_calibration_and_pooled_labels(demo):
    from students.thinktwice.data import pooled_labels, scaled_ego2img, thin_lidar

    b = _batch(demo, 3, start=1)
    assert b["images"].shape == (3, 4, 3, 64, 128) and b["hist_images"].shape == b["images"].shape
    assert b["lidar"].shape == (3, 256, 4) and (b["lidar_count"] <= 256).all()
    assert b["depth"].shape == (3, 4, 8, 16) and b["future_teacher_map2"].shape == (3, 4, 32, 21, 21)
    assert b["history_valid"].all() and not torch.equal(b["pose"], b["hist_pose"]) or not b["history_valid"].any()
    # the calibration of a half-size image maps a point to half its pixel
    m = np.eye(4)
    m[0, 0] = 3.0
    assert scaled_ego2img(m, 0.5)[0, 0] == 1.5 and scaled_ego2img(m, 0.5)[2, 2] == 1.0
    pts = np.arange(40, dtype=np.float32).reshape(10, 4)
    out, n = thin_lidar(pts, 9, 4)  # 9 valid rows, every 3rd: rows 0, 3, 6
    assert n == 3 and np.array_equal(out[:3], pts[[0, 3, 6]]) and not out[3:].any()
    d, s = pooled_labels(np.array([[[5, 1], [3, 9]]], np.float16), np.array([[[1, 2], [3, 4]]], np.uint8), 2)
    assert d.tolist() == [[[1.0]]] and s.tolist() == [[[4]]]  # depth: the nearest; semantics: the block centre


# --- the model's switches ------------------------------------------------------------------------
def test_camera_bev_caches_the_splat_index_per_calibration(demo):
    """The lift-splat index is built once per rig: reused for an equal calibration, rebuilt for another,
    equal to the uncached index, and a cache filled under inference mode still trains."""
    from students.thinktwice import geometry as G
    from students.thinktwice.encoder import BEV_GRID

    cfg = tiny_cfg()
    net = _net(cfg)
    b = _batch(demo, 2, cfg)
    cam = net.encoder.camera_bev
    with torch.inference_mode():
        net(b)
    first = cam._index[2]
    hw = cam._index[1]
    e = b["ego2img"][0].clone()
    assert cam.index(e, hw) is first  # same values, another tensor: reused
    ref = G.splat_index(G.frustum(e, cfg.model.image_hw, hw, cam.depths), BEV_GRID)
    assert torch.equal(first.point, ref.point) and torch.equal(first.cell, ref.cell) and torch.equal(first.pixel, ref.pixel)
    shift = torch.eye(4, dtype=e.dtype)
    shift[0, 3] = -3.0  # every camera 3 m further forward: its frustum points move 3 m ahead
    moved = e @ shift
    other = cam.index(moved, hw)
    exp = G.splat_index(G.frustum(moved, cfg.model.image_hw, hw, cam.depths), BEV_GRID)
    assert other is not first and torch.equal(other.point, exp.point) and torch.equal(other.cell, exp.cell)
    assert not (other.point.shape == first.point.shape and torch.equal(other.cell, first.cell))
    net.train()
    net(b)["waypoints"].sum().backward()  # the index made under inference mode serves autograd


def _grads(net, cfg, b):
    """(loss terms, {parameter: got a non-zero gradient}) after one warm-up step: Deformable DETR's
    initialisation zeroes the attention's offset and weight layers, so at step 0 nothing flows back
    into its queries."""
    from students.thinktwice.loss import thinktwice_loss

    net.train()
    opt = torch.optim.SGD(net.parameters(), lr=1e-3)
    for _ in range(2):
        total, terms = thinktwice_loss(net(b), b, cfg.loss)
        opt.zero_grad()
        total.backward()
        opt.step()
    return terms, {n: (p.grad is not None and float(p.grad.abs().sum()) > 0) for n, p in net.named_parameters()}


def test_every_parameter_gets_gradient_and_decoder_layers_refine(demo):
    cfg = tiny_cfg()
    b = _batch(demo, 4)
    net = _net(cfg)
    terms, has = _grads(net, cfg, b)
    assert all(has.values()), [n for n, g in has.items() if not g][:5]
    assert {"forced_offset", "forced_future_map", "refine_map", "depth", "semantic", "map5"} <= set(terms)
    with torch.no_grad():
        out = net.eval()(b)
    assert out["waypoints_layers"].shape == (4, 3, 4, 2) and out["alpha_layers"].shape == (4, 3, 4, 2)
    assert torch.equal(out["waypoints"], out["waypoints_layers"][:, -1]) and "forced_wp_offsets" not in out  # no forcing in eval
    assert out["look_uv"].shape == (4, 2, 4, 4 * 2, 2)  # layers, cameras, 4 waypoints x 2 heights
    for k, n in ((0, 1), (1, 2)):
        c = tiny_cfg(decoder_layers=k)
        o = _net(c).eval()(b)
        assert o["waypoints_layers"].shape[1] == n and ("refine_maps" in o) == (k > 0)


def test_no_look_no_predict_and_no_teacher_forcing_remove_exactly_their_part(demo):
    b = _batch(demo, 4)
    full = {n for n, _ in _net(tiny_cfg()).named_parameters()}
    # no Look: its modules and the FPN levels only it reads (strides 16, 32; the depth head's 8 stays)
    for switch, gone in (("look", (".look.", "encoder.image.smooth.2.", "encoder.image.smooth.3.")), ("predict", (".predict.",))):
        cfg = tiny_cfg(**{switch: False})
        net = _net(cfg)
        names = {n for n, _ in net.named_parameters()}
        assert names == {n for n in full if not any(g in n for g in gone)}, switch
        terms, has = _grads(net, cfg, b)
        assert all(has.values()), (switch, [n for n, g in has.items() if not g][:3])
        assert ("forced_future_map" in terms) == (switch != "predict")
    cfg = tiny_cfg(teacher_forcing=False)
    net = _net(cfg).train()
    out = net(b)
    assert not any(k.startswith("forced_") for k in out)
    assert {n for n, _ in net.named_parameters()} == full


def test_released_code_departures(demo):
    b = _batch(demo, 4)
    cfg = tiny_cfg(released_lidar_look_zero=True)
    _, has = _grads(_net(cfg), cfg, b)
    assert not any(g for n, g in has.items() if ".look.lidar" in n) and has["decoder.layers.0.look.attn.output_proj.weight"]
    # one camera-look vector for every waypoint
    net = _net(tiny_cfg(released_single_camera_look=True)).eval()
    lk = net.decoder.layers[0].look
    with torch.no_grad():
        e = net.encoder(b)
        from students.tcp.model import measurement_vector

        meas = net.measurements(measurement_vector(b["speed"], b["target_point"], b["command"]))
        co = net.coarse(e["feature"], meas)
        cam = lk.camera(co["waypoints"], co["ctrl"], net.decoder.step_emb, meas, e["feature"], e["levels"], b["ego2img"].float())
        assert torch.equal(cam[:, 0], cam[:, 3])
        paper = _net(tiny_cfg()).decoder.layers[0].look
        paper.load_state_dict(lk.state_dict())
        cam2 = paper.camera(co["waypoints"], co["ctrl"], net.decoder.step_emb, meas, e["feature"], e["levels"], b["ego2img"].float())
        assert not torch.equal(cam2[:, 0], cam2[:, 3])
    # the unused prediction residual: no FFN anywhere, and a layer's future maps ignore the previous layer's
    net = _net(tiny_cfg(released_unused_prediction_residual=True))
    assert not any(".predict.ffn" in n for n, _ in net.named_parameters())
    p = net.decoder.layers[1].predict
    bev, wp, ctrl = torch.rand(2, 32, 21, 21), torch.rand(2, 4, 2), torch.rand(2, 4, 4)
    assert torch.equal(p(bev, wp, ctrl, torch.zeros(2, 4, 32, 21, 21)), p(bev, wp, ctrl, torch.ones(2, 4, 32, 21, 21)))
    p = _net(tiny_cfg()).decoder.layers[1].predict
    assert not torch.equal(p(bev, wp, ctrl, torch.zeros(2, 4, 32, 21, 21)), p(bev, wp, ctrl, torch.ones(2, 4, 32, 21, 21)))


def test_equal_parameter_controls_spend_the_decoder_on_the_head_or_the_backbone():
    from students.thinktwice.model import count_parameters, equal_parameter_config

    full = tiny_cfg().model
    n = count_parameters(full)
    for kind, key in (("mlp", "head_hidden"), ("backbone", "backbone_width")):
        c = equal_parameter_config(full.replace(capacity_control=kind))
        assert c.decoder_layers == 0 and getattr(c, key) > getattr(full, key)
        assert n <= count_parameters(c) and count_parameters(c.replace(**{key: getattr(c, key) - (1 if kind == "mlp" else 8)})) < n
    net = _net(tiny_cfg(capacity_control="mlp"))
    assert net.cfg.decoder_layers == 0 and len(net.decoder.layers) == 0


def test_bad_input_gives_clear_errors(demo, tmp_path):
    from students.thinktwice.data import ThinkTwiceFrames, check_map_shapes

    with pytest.raises(ValueError, match="stores 128x64 cameras"):
        ThinkTwiceFrames(demo, "all", tiny_cfg(source_hw=[96, 192]).model)
    with pytest.raises(ValueError, match="map 3 is .*expects \\(64, 9, 9\\)"):
        check_map_shapes(ThinkTwiceFrames(demo, "all", tiny_cfg().model).base, {3: (64, 9, 9)})
    with pytest.raises(FileNotFoundError, match="is not a folder"):
        ThinkTwiceFrames(tmp_path / "none", "all", tiny_cfg().model)
    with pytest.raises(ValueError, match="look_heads"):
        tiny_cfg(look_embed=15, look_heads=2)


def test_teacher_forcing_feeds_the_ground_truth(demo):
    from students.thinktwice.decoder import beta_from_raw, raw_from_beta

    cfg = tiny_cfg()
    b = _batch(demo, 4)
    net = _net(cfg).train()
    gw, gc = net.ground_truth(b)
    a, bt = beta_from_raw(gc, cfg.model.min_concentration)
    assert torch.allclose(a[:, 0], b["label_alpha"], rtol=1e-3) and torch.allclose(bt[:, 0], b["label_beta"], rtol=1e-3)
    assert torch.equal(gw, b["waypoints"])
    x = torch.tensor([[0.5, 3.0]]), torch.tensor([[1200.0, 2.0]])
    assert torch.allclose(torch.cat(beta_from_raw(raw_from_beta(*x, 1e-3), 1e-3), -1), torch.cat(x, -1), rtol=1e-4)
    torch.manual_seed(5)
    o1 = net(b)
    b2 = {**b, "waypoints": b["waypoints"] + 3.0}
    torch.manual_seed(5)
    o2 = net(b2)
    assert torch.equal(o1["waypoints_layers"], o2["waypoints_layers"])  # the free pass never sees the labels
    assert not torch.equal(o1["forced_future_maps"], o2["forced_future_maps"])  # the forced pass does


# --- losses / training ---------------------------------------------------------------------------
def test_focal_loss_on_hand_made_logits():
    from students.thinktwice.loss import sigmoid_focal_loss

    logits = torch.tensor([[[4.0]], [[-4.0]]]).view(1, 2, 1, 1)  # class 0 confident
    good = sigmoid_focal_loss(logits, torch.zeros(1, 1, 1, dtype=torch.long))
    bad = sigmoid_focal_loss(logits, torch.ones(1, 1, 1, dtype=torch.long))
    p = torch.sigmoid(torch.tensor(4.0))
    # right class: alpha (1-p)^2 (-log p) for the target and (1-alpha) (1-p)^2 (-log p) for the other, mean over 2
    expect = (0.25 * (1 - p) ** 2 * -torch.log(p) + 0.75 * (1 - p) ** 2 * -torch.log(p)) / 2
    assert torch.isclose(good, expect, rtol=1e-5) and bad > 100 * good


def _moderate(b: dict[str, torch.Tensor], kappa: float = 40.0) -> dict[str, torch.Tensor]:
    """The batch with every action label's concentration alpha + beta capped at ``kappa``, its mean kept."""
    out = dict(b)
    for a, be in (("label_alpha", "label_beta"), ("future_label_alpha", "future_label_beta")):
        k = b[a] + b[be]
        s = torch.where(k > kappa, kappa / k.clamp_min(1e-9), torch.ones_like(k))
        out[a], out[be] = b[a] * s, b[be] * s
    return out


def test_tiny_model_overfits_frames(demo):
    """Gradient reaches the decoder's targets: 8 frames are memorised, the waypoint and the action terms
    (every layer) fall at least 10x and the total 4x. The tiny collection's teacher is very sharp
    (alpha ~ 1300-9000): those labels take thousands of steps at Adam's step size, so here they keep
    their means and are capped at alpha + beta = 40 (:func:`_moderate`)."""
    from students.thinktwice.loss import thinktwice_loss

    cfg = tiny_cfg(decoder_layers=1)
    b = _moderate(_batch(demo, 8))
    net = _net(cfg).train()
    opt = torch.optim.Adam(net.parameters(), lr=3e-3)
    first = None
    for step in range(250):
        total, t = thinktwice_loss(net(b), b, cfg.loss)
        if first is None:
            first = t
        ok = t["waypoint"] < first["waypoint"] / 10 and t["action"] < first["action"] / 10 and sum(t.values()) < sum(first.values()) / 4
        if ok:
            break
        opt.zero_grad()
        total.backward()
        opt.step()
    assert ok, (step, {k: (round(first[k], 3), round(t[k], 3)) for k in first})


def test_save_load_gives_identical_actions_and_train_runs(demo, tmp_path):
    from students.checkpoint import load_model, save_model
    from students.train import train

    cfg = tiny_cfg()
    net = _net(cfg, seed=1).eval()
    p = save_model(tmp_path / "m.pt", "thinktwice", cfg, net)
    name, cfg2, net2, _ = load_model(p, expect="thinktwice")
    assert name == "thinktwice" and cfg2 == cfg
    b = _batch(demo, 2)
    with torch.no_grad():
        o1, o2 = net(b), net2(b)
    assert torch.equal(o1["alpha"], o2["alpha"]) and torch.equal(o1["waypoints"], o2["waypoints"])
    row = train("thinktwice", cfg, demo, tmp_path / "run", log=lambda _m: None)
    assert row["epoch"] == 1 and np.isfinite(row["val_loss"])
    doc = __import__("json").loads((tmp_path / "run" / "config.json").read_text())
    assert set(doc["target_scales"]) == {"teacher_feature", "teacher_map2", "teacher_map3", "teacher_map4", "teacher_map5"}


# --- control and the agent -------------------------------------------------------------------------
def test_released_control_rules():
    from students.thinktwice.control import ThinkTwiceController

    c = ThinkTwiceControlConfig()
    straight = np.array([[1.0, 0.0], [2.0, 0.0], [3.0, 0.0], [4.0, 0.0]])  # 2 m/s desired
    ctl = ThinkTwiceController(c, tick_hz=10.0)
    th, st, br, _ = ctl.step(0.5, 0.0, straight, 1.0, np.array([20.0, 0.0]))
    assert (th, br) == (c.throttle, 0.0)  # go, capped at 0.6
    th, _, br, _ = ctl.step(-0.3, 0.0, straight, 1.0, np.array([20.0, 0.0]))
    assert (th, br) == (0.0, 1.0)  # the head brakes 0.3 > 0.2
    th, _, br, _ = ctl.step(0.5, 0.0, straight, 4.0, np.array([20.0, 0.0]))
    assert br == 1.0  # the PID brakes: 4 m/s is over 1.1 x the desired 2 m/s
    th, _, br, _ = ctl.step(0.5, 0.3, straight * 2, 2.0, np.array([20.0, 0.0]))
    assert (th, br) == (c.crawl_throttle, 0.0)  # turning above 1.5 m/s: crawl
    # standing with a braking head: after stuck_s it creeps (the PID does not brake hard)
    stop = np.zeros((4, 2)) + 1e-3
    ctl = ThinkTwiceController(c, tick_hz=10.0)
    got = [ctl.step(-0.3, 0.0, stop, 0.0, np.array([20.0, 0.0]))[:3] for _ in range(13)]
    assert all(g[2] == 1.0 for g in got[:11]) and got[11][0] == c.throttle and got[11][2] == 0.0


def test_thinktwice_is_a_drop_in_leaderboard_agent(tmp_path):
    from students.checkpoint import save_model
    from tt_agents.registry import agent_factory, load_agent
    from tt_leaderboard.agent import validate_sensors
    from tt_leaderboard.runner import run_suite

    cfg = tiny_cfg(lidar_max_points=4096)
    p = save_model(tmp_path / "tt.pt", "thinktwice", cfg, _net(cfg))
    agent = load_agent("thinktwice", {"checkpoint": str(p)})
    assert not agent.privileged
    specs = validate_sensors(agent.sensors(), privileged=False, supervision=False)
    cams = [s for s in specs if s["type"] == "sensor.camera.rgb"]
    assert [(c["x"], c["y"], c["yaw"]) for c in cams] == [(1.5, 0.0, 0.0), (0.0, -0.3, -90.0), (0.0, 0.3, 90.0), (-1.6, 0.0, 180.0)]
    assert any(s["type"] == "sensor.lidar.ray_cast" for s in specs)
    res = run_suite(agent_factory("thinktwice", {"checkpoint": str(p)}), "smoke", shard=(0, 3))
    recs = res["_checkpoint"]["records"]
    assert len(recs) == 1 and recs[0]["status"] and "score_composed" in recs[0]["scores"]
    # the video overlay: the waypoints of the debug land in the front camera
    agent.debug = {"waypoints_layers": np.array([[[6.0, 0.0], [8.0, 0.0], [10.0, 0.0], [12.0, 0.0]]] * 2),
                   "look_uv": np.full((2, 4, 8, 2), 0.5), "look_valid": np.ones((2, 4, 8), bool)}
    img = agent.draw("front", np.zeros((160, 320, 3), np.uint8))
    assert img.any() and img[:, 150:170].any() and not img[:, :100].any()  # straight ahead: the middle columns
    assert not agent.draw("back", np.zeros((160, 320, 3), np.uint8))[:, :140].any()


def test_layer_report_matches_the_training_diagnostics(demo, tmp_path):
    """``thinktwice student layers``: one row per layer whose waypoint error is the loss's
    ``wp_l1_layer{i}`` on the same frames (another code path), controls and restarts in range."""
    from students.checkpoint import save_model
    from students.thinktwice.layers import format_layer_errors, layer_errors
    from students.thinktwice.loss import thinktwice_loss

    cfg = tiny_cfg()
    net = _net(cfg)
    p = save_model(tmp_path / "tt.pt", "thinktwice", cfg, net)
    rows = layer_errors(p, demo, split="all", frames=None, batch_size=7)
    assert [r["layer"] for r in rows] == list(range(cfg.model.decoder_layers + 1))
    b = _batch(demo, rows[0]["frames"], cfg)
    net.eval()
    with torch.no_grad():
        _, parts = thinktwice_loss(net(b), b, cfg.loss)
    for r in rows:
        assert r["wp_l1"] == pytest.approx(parts[f"wp_l1_layer{r['layer']}"], rel=1e-5)
        assert r["wp_l1_t1"] < r["wp_l1_t4"]  # an untrained head is off by more further out
        assert 0.0 <= r["acc_l1"] <= 2.0 and 0.0 <= r["steer_l1"] <= 2.0
        assert np.isnan(r["restart_go"]) if r["restart_frames"] == 0 else 0.0 <= r["restart_go"] <= 1.0
    table = format_layer_errors(rows)
    assert table.count("\n| ") == len(rows) + 1 and "wp_l1_t4" in table
    with pytest.raises(ValueError, match="split"):
        layer_errors(p, demo, split="nope")


def test_drive_video_draws_every_layers_waypoints_and_the_look(tmp_path, monkeypatch):
    """``thinktwice drive --agent thinktwice --video``: on a 40 m route the video holds one frame per tick, and every
    front-camera tile after the agent's first step carries the overlay: the coarse head's and each layer's waypoint dots
    (red → green) and the Look's reference points (yellow crosses), drawn from the step's own outputs."""
    import cv2
    import yaml

    from students.checkpoint import save_model
    from students.thinktwice.agent import ThinkTwiceAgent
    from tt_cli.main import main

    cfg = tiny_cfg(lidar_max_points=4096)
    ck = save_model(tmp_path / "tt.pt", "thinktwice", cfg, _net(cfg))
    (tmp_path / "r.xml").write_text('<routes><route id="0" town="town01" weather="Clear" daylight="Noon">'
                                    '<waypoint x="496.318" y="-1.750" z="0.0"/><waypoint x="456.318" y="-1.750" z="0.0"/></route></routes>')
    (tmp_path / "s.json").write_text('{"routes": {}}')
    (tmp_path / "b.yaml").write_text(yaml.safe_dump({"version": 1, "suites": {"short": {
        "towns": ["town01"], "routes": "r.xml", "scenarios": "s.json", "traffic": {"vehicles": 0, "pedestrians": 0}}}}))
    drawn: list[dict] = []
    draw = ThinkTwiceAgent.draw

    def spy(self, camera, image):
        before = image.copy()
        out = draw(self, camera, image)
        if camera == "front":
            d = self.debug
            drawn.append({"changed": int((out != before).any(-1).sum()), "layers": len(d["waypoints_layers"]),
                          "look": int(d["look_valid"][-1, 0].sum()) if d.get("look_valid") is not None else 0})
        return out

    monkeypatch.setattr(ThinkTwiceAgent, "draw", spy)
    video = tmp_path / "out" / "v.mp4"
    assert main(["drive", "--agent", "thinktwice", "--config", json.dumps({"checkpoint": str(ck)}), "--suite", "short",
                 "--route", "0", "--benchmarks", str(tmp_path / "b.yaml"), "--video", str(video)]) == 0
    cap = cv2.VideoCapture(str(video))
    frames = int(cap.get(cv2.CAP_PROP_FRAME_COUNT))
    ok, first = cap.read()
    assert ok and first.shape == (320, 960, 3)  # two rows of three 320 x 160 tiles
    assert frames >= 20 and len(drawn) >= frames - 1  # one dashboard per tick; the first tick has no agent step yet
    assert all(d["layers"] == cfg.model.decoder_layers + 1 for d in drawn)
    assert all(d["changed"] > 0 for d in drawn)
    assert sum(d["look"] for d in drawn) > 0  # the Look's points fall in the front camera on some ticks
