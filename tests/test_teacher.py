"""The Roach-like teacher: Beta distribution, policy under SB3 PPO, reward terms, save/load, export."""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import torch as th
from torch.distributions import Beta

from teacher.distributions import BetaDistribution, beta_mode
from teacher.env import (
    LateralDeviation,
    MultiTownEnv,
    RewardConfig,
    acc_to_control,
    control_to_acc,
    desired_speed,
    hazard_speed,
    pedestrian_hazard_distance,
    step_reward_terms,
    terminal_reward,
    vehicle_hazard_distance,
)
from teacher.policy import conv_output_shapes, default_convs, export_features
from tt_agents.autopilot import CONFLICT_REASONS

th.set_num_threads(1)

TINY_BEV = {"size_px": 48, "pixels_per_meter": 1.25}  # Roach's 38.4 m view at 48 px
TINY_ENV = {"towns": ["town01"], "suite_share": 0.0, "route_length": [100.0, 200.0], "density_range": None}


# --------------------------------------------------------------------------------------------------
# Beta distribution
# --------------------------------------------------------------------------------------------------
def test_beta_log_prob_and_entropy_match_torch():
    g = th.Generator().manual_seed(0)
    alpha = th.rand(64, 2, generator=g) * 5 + 0.2
    beta = th.rand(64, 2, generator=g) * 5 + 0.2
    d = BetaDistribution(2, -1.0, 1.0).proba_distribution(alpha, beta)
    a = th.rand(64, 2, generator=g) * 1.8 - 0.9
    ref = Beta(alpha, beta)
    u = (a + 1) / 2
    expect = (ref.log_prob(u) - math.log(2.0)).sum(-1)  # density of the rescaled variable
    assert th.allclose(d.log_prob(a), expect, atol=1e-5)
    assert th.allclose(d.entropy(), (ref.entropy() + math.log(2.0)).sum(-1), atol=1e-5)
    # unit interval: no Jacobian term
    d01 = BetaDistribution(2, 0.0, 1.0).proba_distribution(alpha, beta)
    assert th.allclose(d01.log_prob(u), ref.log_prob(u).sum(-1), atol=1e-5)
    # the exploration KL is torch's
    assert th.allclose(d.kl_to(th.ones(64, 2), th.ones(64, 2)),
                       th.distributions.kl_divergence(ref, Beta(th.ones(64, 2), th.ones(64, 2))).sum(-1), atol=1e-5)


def test_beta_mode_rules():
    a = th.tensor([3.0, 0.8, 4.0, 0.5, 1.0, 2.0])
    b = th.tensor([2.0, 5.5, 0.9, 0.7, 1.0, 1.0])
    m = beta_mode(a, b)
    assert m[0].item() == pytest.approx((3 - 1) / (3 + 2 - 2))  # both > 1: interior mode
    assert m[1].item() == 0.0  # alpha <= 1 < beta: lower edge (e.g. the emergency-brake label 0.8/5.5)
    assert m[2].item() == 1.0  # alpha > 1 >= beta: upper edge
    assert m[3].item() == pytest.approx(0.5 / 1.2)  # both <= 1: the mean
    assert m[4].item() == pytest.approx(0.5)  # uniform: the mean
    assert m[5].item() == 1.0  # beta == 1 < alpha: upper edge
    d = BetaDistribution(6, -1.0, 1.0).proba_distribution(a[None], b[None])
    assert th.allclose(d.mode()[0], 2 * m - 1)
    assert th.allclose(d.get_actions(deterministic=True), d.mode())


def test_beta_sampling_range_and_sb3_api():
    th.manual_seed(0)
    alpha = th.tensor([[0.05, 50.0], [300.0, 0.05]]).repeat(500, 1)
    beta = th.tensor([[50.0, 0.05], [0.05, 300.0]]).repeat(500, 1)
    dist = BetaDistribution(2, -1.0, 1.0)
    a = dist.actions_from_params(alpha, beta)
    assert a.shape == (1000, 2)
    assert th.all(a >= -1.0) and th.all(a <= 1.0)
    # extreme samples stay strictly inside so that stored actions have finite log-probs
    a2, lp = dist.log_prob_from_params(alpha, beta)
    assert th.isfinite(lp).all() and th.isfinite(dist.log_prob(th.tensor([[-1.0, 1.0]]).repeat(1000, 1))).all()
    # sample mean of a moderate Beta matches the rescaled mean
    d = BetaDistribution(1, -1.0, 1.0).proba_distribution(th.full((20000, 1), 2.0), th.full((20000, 1), 5.0))
    assert d.sample().mean().item() == pytest.approx(2 * 2 / 7 - 1, abs=0.02)


def test_beta_head_init_and_floor():
    dist = BetaDistribution(2, -1.0, 1.0, min_concentration=1e-3, dist_init=[[1.0, 2.5], [1.0, 1.0]])
    head = dist.proba_distribution_net(16)
    with th.no_grad():
        head.linear.weight.zero_()
    al, be = head(th.randn(3, 16))
    assert th.allclose(al, th.tensor([1.0, 1.0]).expand(3, 2), atol=1e-4)
    assert th.allclose(be, th.tensor([2.5, 1.0]).expand(3, 2), atol=1e-4)
    with th.no_grad():
        head.linear.bias.fill_(-50.0)
    al, be = head(th.randn(3, 16))
    assert th.all(al >= 1e-3) and th.all(be >= 1e-3)


# --------------------------------------------------------------------------------------------------
# reward terms on hand-made states
# --------------------------------------------------------------------------------------------------
def test_desired_speed_with_hazards():
    c = RewardConfig()
    assert desired_speed(c) == 6.0
    assert desired_speed(c, vehicle=20.0) == 6.0
    assert desired_speed(c, vehicle=13.0) == pytest.approx(6.0)
    assert desired_speed(c, vehicle=10.5) == pytest.approx(6.0 * 2.5 / 5)  # 8 m stop + 5 m ramp
    assert desired_speed(c, vehicle=7.0) == 0.0
    assert desired_speed(c, pedestrian=8.0) == pytest.approx(6.0 * 2 / 5)  # 6 m stop
    assert desired_speed(c, light=7.5) == pytest.approx(3.0)  # 5 m stop
    assert desired_speed(c, stop_sign=4.0) == 0.0
    # the minimum over hazards
    assert desired_speed(c, vehicle=12.0, light=6.0) == pytest.approx(min(6 * 4 / 5, 6 * 1 / 5))
    assert hazard_speed(None, 5, 5, 6) == 6.0


def test_step_terms_speed_position_rotation_action():
    c = RewardConfig()
    t = step_reward_terms(c, speed=6.0, v_des=6.0, lateral_m=0.0, heading_error=0.0, steer=0.1, last_steer=0.1)
    assert t == {"r_speed": 1.0, "r_position": 0.0, "r_rotation": 0.0, "r_action": 0.0}
    # speed term with a hazard: v_des 0 and driving 3 m/s
    v_des = desired_speed(c, vehicle=8.0)
    t = step_reward_terms(c, speed=3.0, v_des=v_des, lateral_m=1.0, heading_error=-0.3, steer=0.0, last_steer=0.05)
    assert t["r_speed"] == pytest.approx(1 - 3 / 6)
    assert t["r_position"] == pytest.approx(-0.5)
    assert t["r_rotation"] == pytest.approx(-0.3)
    assert t["r_action"] == pytest.approx(-0.1)
    # heading error wraps; a steer change below 0.01 is not penalised
    t = step_reward_terms(c, speed=0.0, v_des=6.0, lateral_m=-2.0, heading_error=2 * math.pi - 0.2, steer=0.505, last_steer=0.5)
    assert t["r_speed"] == pytest.approx(0.0)
    assert t["r_position"] == pytest.approx(-1.0)
    assert t["r_rotation"] == pytest.approx(-0.2)
    assert t["r_action"] == 0.0


def test_terminal_penalties():
    assert terminal_reward("collision", 4.0) == pytest.approx(-5.0)
    assert terminal_reward("red_light", 2.0) == pytest.approx(-3.0)
    assert terminal_reward("stop_sign", 1.5) == pytest.approx(-2.5)
    assert terminal_reward("blocked", 0.0) == -1.0
    assert terminal_reward("lateral_deviation", 5.0) == -1.0
    assert terminal_reward("route_completed", 5.0) == 0.0
    assert terminal_reward(None, 5.0) == 0.0


def test_lateral_deviation_threshold():
    lat = LateralDeviation(3.5, 0.8, 0.5)
    assert not any(lat.update(x) for x in (0.0, 1.0, 1.7, 2.4, 3.1, 3.5))
    assert lat.update(3.6)  # creeping past 3.5 m
    lat.reset(0.2)
    assert not lat.update(4.0)  # a jump of > 0.8 m in a tick (the route switched lanes) is allowed
    assert not lat.update(3.9)  # getting back: the threshold is the last distance (4.0)
    assert not lat.update(3.9)
    assert lat.update(4.0)  # drifting away again past max(3.5, last)
    lat.reset(0.0)
    assert not lat.update(0.7) and not lat.update(1.4)  # < 0.8 m per tick below 3.5 m: fine


def test_hazard_geometry():
    ego, yaw = (0.0, 0.0), 0.0  # facing +x; +y is the ego's right
    boxes = np.array([[10.0, 0.5, 0.0, 4.5, 2.0], [5.0, 3.5, 0.0, 4.5, 2.0], [-5.0, 0.0, 0.0, 4.5, 2.0]])
    assert vehicle_hazard_distance(ego, yaw, boxes, 13.0, 2.0) == pytest.approx(math.hypot(10, 0.5))
    assert vehicle_hazard_distance(ego, yaw, boxes[1:], 13.0, 2.0) is None  # next lane / behind
    assert vehicle_hazard_distance(ego, yaw, boxes[:1], 9.0, 2.0) is None  # beyond reach
    # rotated ego facing +y: a car 6 m ahead in its frame
    assert vehicle_hazard_distance(ego, math.pi / 2, np.array([[0.0, 6.0, 0.0, 4.5, 2.0]]), 13.0, 2.0) == pytest.approx(6.0)
    # pedestrian 8 m ahead, 4 m to the side, walking across at 1.5 m/s -> hazard via look-ahead
    ped = np.array([[8.0, 4.0, 0.0, 0.8, 0.8]])
    assert pedestrian_hazard_distance(ego, yaw, ped, np.array([[0.0, -1.5]]), 11.0, 2.5) == pytest.approx(math.hypot(8, 4))
    assert pedestrian_hazard_distance(ego, yaw, ped, np.array([[0.0, 1.5]]), 11.0, 2.5) is None  # walking away


def test_action_mapping():
    assert acc_to_control(0.7, -0.2) == (0.7, -0.2, 0.0)
    assert acc_to_control(-0.4, 0.3) == (0.0, 0.3, 0.4)
    assert acc_to_control(2.0, -3.0) == (1.0, -1.0, 0.0)
    assert control_to_acc(0.0, 0.1, 1.0) == (-1.0, 0.1)
    assert control_to_acc(0.5, 0.1, 0.0) == (0.5, 0.1)


def test_wrapper_reward_is_the_sum_of_its_terms():
    env = MultiTownEnv(TINY_ENV, None, TINY_BEV, vehicles=5, pedestrians=2)
    obs, info = env.reset(seed=3)
    assert obs["bev"].shape == (15, 48, 48) and obs["bev"].dtype == np.uint8 and obs["state"].shape == (6,)
    assert env.observation_space.contains(obs)
    steer = 0.0
    for k in range(30):
        steer = 0.2 if k % 2 else 0.0
        obs, r, te, tr, info = env.step(np.array([0.6, steer], np.float32))
        terms = info["r_speed"] + info["r_position"] + info["r_rotation"] + info["r_action"] + info["r_terminal"]
        assert r == pytest.approx(terms)
        assert info["r_action"] == pytest.approx(-0.1 if k else 0.0)  # steer alternates from the 2nd tick
        assert info["r_speed"] == pytest.approx(1 - abs(env.world.ego.forward_speed - info["v_des"]) / 6.0)
        if te or tr:
            break
    assert env.world.control[0] == pytest.approx(0.6) and env.world.control[2] == 0.0
    env.step(np.array([-0.5, 0.0], np.float32))
    assert env.world.control[0] == 0.0 and env.world.control[2] == pytest.approx(0.5)
    env.close()


def test_town05_is_never_a_training_town():
    with pytest.raises(ValueError, match="held-out"):
        MultiTownEnv({"towns": ["town01", "town05"]})
    env = MultiTownEnv(TINY_ENV, None, TINY_BEV, vehicles=0, pedestrians=0)
    with pytest.raises(ValueError, match="held-out"):
        env.reset(seed=0, options={"town": "town05"})


def test_teacher_validation_suites_are_training_towns_and_the_long_one_regenerates(tmp_path):
    from teacher.val_suites import DATA_DIR, LENGTH_M, LONG_SUITE, write_long
    from tt_envs.leaderboard.benchmarks import load_benchmarks
    from tt_envs.leaderboard.routes_io import TRAINING_TOWNS

    bench = load_benchmarks(Path(__file__).resolve().parent.parent / "teacher" / "configs" / "benchmarks_teacher.yaml")
    for name in ("teacher_val", LONG_SUITE):
        towns = {rd.town for rd in bench.suite(name).route_defs}
        assert towns == set(TRAINING_TOWNS), (name, towns)
    long_routes = bench.suite(LONG_SUITE).route_defs
    assert len(long_routes) == 12 and all(LENGTH_M[0] <= rd.length <= LENGTH_M[1] for rd in long_routes)
    # the packaged files are exactly what the generator writes (deterministic, not hand-edited)
    for f in write_long(tmp_path):
        assert f.read_bytes() == (DATA_DIR / f.name).read_bytes(), f.name


# --------------------------------------------------------------------------------------------------
# the policy under PPO, save/load, export
# --------------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def tiny_model(tmp_path_factory):
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv

    from teacher.policy import RoachPolicy

    venv = DummyVecEnv([lambda: MultiTownEnv(TINY_ENV, None, TINY_BEV, vehicles=5, pedestrians=2)])
    model = PPO(RoachPolicy, venv, n_steps=128, batch_size=64, n_epochs=2, learning_rate=1e-4, gamma=0.99,
                gae_lambda=0.9, target_kl=None, normalize_advantage=False, seed=0, device="cpu", verbose=0)
    model.teacher_meta = {"bev": TINY_BEV}
    before = [p.detach().clone() for p in model.policy.parameters()]
    model.learn(total_timesteps=256)
    path = tmp_path_factory.mktemp("teacher") / "tiny.zip"
    model.save(path)
    yield model, venv, path, before
    venv.close()


def test_policy_learns_under_sb3_ppo(tiny_model):
    model, venv, _path, before = tiny_model
    assert model.num_timesteps >= 256
    after = list(model.policy.parameters())
    assert all(th.isfinite(p).all() for p in after)
    assert any(not th.equal(a, b) for a, b in zip(after, before))  # PPO updated the network
    shapes = model.policy.features_extractor.map_shapes
    assert shapes[2:] == [(32, 21, 21), (64, 10, 10), (128, 4, 4), (256, 2, 2)]  # Roach's maps 3-6
    assert model.policy.features_extractor.features_dim == 256


def test_save_load_gives_identical_actions(tiny_model):
    from stable_baselines3 import PPO

    from teacher.checkpoint import load_teacher

    model, venv, path, _ = tiny_model
    obs = venv.reset()
    a0, _ = model.predict(obs, deterministic=True)
    loaded = PPO.load(path, device="cpu")
    a1, _ = loaded.predict(obs, deterministic=True)
    np.testing.assert_array_equal(a0, a1)
    assert loaded.teacher_meta == {"bev": TINY_BEV}
    t = load_teacher(path)
    out = export_features(t.policy, obs["bev"], obs["state"])
    np.testing.assert_allclose(out["action"], a0, atol=1e-6)
    assert t.bev_spec.size_px == 48 and t.bev_spec.pixels_per_meter == 1.25


def test_feature_export_matches_forward(tiny_model):
    model, venv, _path, _ = tiny_model
    pol = model.policy
    rng = np.random.default_rng(0)
    frames = [venv.reset()]
    for _ in range(4):
        frames.append(venv.step(rng.uniform(-1, 1, (1, 2)).astype(np.float32))[0])
    bev = np.concatenate([f["bev"] for f in frames])
    state = np.concatenate([f["state"] for f in frames])
    out = export_features(model, bev, state, batch_size=2)  # chunked on purpose
    n = len(bev)
    assert out["action"].shape == (n, 2) and out["value"].shape == (n,)
    assert out["alpha"].shape == (n, 2) and out["beta"].shape == (n, 2) and (out["alpha"] > 0).all()
    assert out["feature"].shape == (n, 256)
    assert [m.shape[1:] for m in out["maps"]] == conv_output_shapes(15, 48, default_convs(48)) and len(out["maps"]) == 6
    obs_t, _ = pol.obs_to_tensor({"bev": bev, "state": state})
    with th.no_grad():
        act, val, logp = pol.forward(obs_t, deterministic=True)
        dist = pol.get_distribution(obs_t)
        feat = pol.extract_features(obs_t)
        m = pol.features_extractor.conv_maps(obs_t["bev"].float() / 255.0)
    np.testing.assert_allclose(out["action"], act.numpy(), atol=1e-5)
    np.testing.assert_allclose(out["value"], val.numpy()[:, 0], atol=1e-5)
    np.testing.assert_allclose(out["log_prob"], logp.numpy(), atol=1e-4)
    np.testing.assert_allclose(out["alpha"], dist.alpha.numpy(), atol=1e-5)
    np.testing.assert_allclose(out["beta"], dist.beta.numpy(), atol=1e-5)
    np.testing.assert_allclose(out["feature"], feat.numpy(), atol=1e-5)
    for a, b in zip(out["maps"], m):
        np.testing.assert_allclose(a, b.numpy(), atol=1e-5)
    one = export_features(model, bev[0], state[0])  # a single frame
    np.testing.assert_allclose(one["action"], out["action"][0], atol=1e-5)
    assert one["maps"][5].shape == (256, 2, 2)


def test_large_batches_reach_the_convs_channels_last_with_the_same_values(tiny_model):
    from teacher.policy import CHANNELS_LAST_MIN_BATCH, to_conv_layout

    model, _venv, _path, _ = tiny_model
    pol = model.policy
    rng = np.random.default_rng(1)
    n = CHANNELS_LAST_MIN_BATCH
    bev = th.as_tensor(rng.integers(0, 256, (n, 15, 48, 48), dtype=np.uint8))
    state = th.as_tensor(rng.normal(size=(n, 6)).astype(np.float32))
    big = to_conv_layout(bev)
    assert big.is_contiguous(memory_format=th.channels_last) and not bev.is_contiguous(memory_format=th.channels_last)
    assert th.equal(big, bev)
    small = to_conv_layout(bev[: n - 1])
    assert small.is_contiguous() and not small.is_contiguous(memory_format=th.channels_last)
    seen: list[th.Tensor] = []
    hook = pol.features_extractor.convs[0].register_forward_pre_hook(lambda _m, args: seen.append(args[0]))
    try:
        with th.no_grad():
            feat = pol.extract_features({"bev": bev, "state": state})  # one batch of n: channels-last
            per_frame = th.cat([pol.extract_features({"bev": bev[i : i + 1], "state": state[i : i + 1]})
                                for i in range(n)])  # batches of 1: NCHW
    finally:
        hook.remove()
    assert seen[0].is_contiguous(memory_format=th.channels_last) and seen[0].dtype == th.float32
    assert all(not s.is_contiguous(memory_format=th.channels_last) for s in seen[1:])
    np.testing.assert_allclose(feat.numpy(), per_frame.numpy(), atol=1e-5)
    out = export_features(model, bev.numpy(), state.numpy(), batch_size=n)
    assert all(m.flags["C_CONTIGUOUS"] for m in out["maps"])
    np.testing.assert_allclose(out["feature"], per_frame.numpy(), atol=1e-5)


def _drive_roach(agent, vehicles: int, ticks: int):
    """Drive ``agent`` for ``ticks`` on town01 (seed 0, no pedestrians); the world and the controls."""
    from tt_agents.sensor_interface import SensorInterface, global_plans
    from tt_envs.world import World, WorldConfig

    world = World(WorldConfig(town="town01", vehicles=vehicles, pedestrians=0))
    world.reset(0)
    sensors = SensorInterface(agent.sensors(), privileged=True)
    agent.set_world(world)
    agent.set_global_plan(*global_plans(world))
    controls = []
    for _ in range(ticks):
        c = agent(sensors.read(world), world.time)
        controls.append(c)
        world.step(c.throttle, c.steer, c.brake)
    return world, controls


def test_roach_agent_drives_a_world(tiny_model, tmp_path):
    from tt_agents.base import Control
    from tt_agents.registry import load_agent

    _model, _venv, path, _ = tiny_model
    agent = load_agent("roach", {"checkpoint": str(path)})
    assert agent.privileged
    _world, controls = _drive_roach(agent, vehicles=3, ticks=5)
    assert len(controls) == 5 and all(isinstance(c, Control) for c in controls)
    assert agent.last_output["feature"].shape == (256,)
    with pytest.raises(FileNotFoundError, match="does not exist"):
        load_agent("roach", str(tmp_path / "missing.zip"))


def test_roach_agent_without_shipped_checkpoint_is_a_clear_error(monkeypatch, tmp_path):
    import tt_agents.roach as roach

    monkeypatch.setattr(roach, "DEFAULT_CHECKPOINT", tmp_path / "roach.zip")
    with pytest.raises(FileNotFoundError, match="no teacher checkpoint is shipped"):
        roach.RoachAgent(None)


def test_config_and_cli():
    from typer.testing import CliRunner

    from teacher.cli import teacher_app
    from teacher.train import load_config, policy_kwargs_of

    cfg = load_config()
    assert cfg["bev"]["size_px"] == 96 and "town05" not in cfg["env"]["towns"]
    pk = policy_kwargs_of(cfg)
    assert pk["net_arch"] == {"pi": [256, 256], "vf": [256, 256]}
    with pytest.raises(ValueError, match="unknown key"):
        load_config(overrides={"bogus": 1})
    with pytest.raises(ValueError, match="held-out"):
        load_config(overrides={"env": {"towns": ["town05"]}})
    res = CliRunner().invoke(teacher_app, ["--help"])
    assert res.exit_code == 0 and "train" in res.output and "export" in res.output


def test_state_mask_hides_previous_throttle_and_brake():
    from gymnasium import spaces

    from teacher.policy import RoachFeatures

    space = spaces.Dict({"bev": spaces.Box(0, 255, (15, 48, 48), np.uint8), "state": spaces.Box(-np.inf, np.inf, (6,), np.float32)})
    fe = RoachFeatures(space, state_mask=[0, 1, 0, 1, 1, 1])
    bev = th.rand(2, 15, 48, 48)
    s = th.tensor([[0.0, 0.1, 1.0, 0.2, 3.0, 0.0], [0.9, 0.1, 0.0, 0.2, 3.0, 0.0]])
    f = fe({"bev": bev[:1].expand(2, -1, -1, -1), "state": s})
    assert th.allclose(f[0], f[1])  # throttle / brake differ, nothing else
    s2 = s.clone()
    s2[1, 4] = 5.0
    assert not th.allclose(*fe({"bev": bev[:1].expand(2, -1, -1, -1), "state": s2}))
    assert "_state_mask" not in fe.state_dict()  # checkpoints stay loadable without it
    with pytest.raises(ValueError, match="state_mask"):
        RoachFeatures(space, state_mask=[1, 0])


# --------------------------------------------------------------------------------------------------
# BC warm start, run bookkeeping, shipping
# --------------------------------------------------------------------------------------------------
def test_frame_store_weights_sampling_and_round_trip(tmp_path):
    from teacher.bc import FrameStore

    fs = FrameStore((15, 4, 4))
    bev = np.zeros((10, 15, 4, 4), np.uint8)
    bev[:, 0, 0, 0] = np.arange(10)
    st, lab = np.zeros((10, 6), np.float32), np.zeros((10, 2), np.float32)
    fs.add(bev, st, lab, np.arange(10.0), by_expert=True, weights=[1.0] * 9 + [9.0])
    draws = fs.sampler(np.random.default_rng(0))(20000)
    share = np.mean(draws == 9)
    assert share == pytest.approx(9 / 18, abs=0.02)  # weight 9 among nine of weight 1
    assert draws.min() >= 0 and draws.max() <= 9
    with pytest.raises(ValueError, match="weights"):
        fs.add(bev[:2], st[:2], lab[:2], [0.0, 0.0], by_expert=False, weights=[1.0])
    fs.save(tmp_path / "d.npz")
    back = FrameStore.load(tmp_path / "d.npz")
    assert back.weights == fs.weights and len(back) == 10
    b, *_ = back.batch(np.array([9, 3]))
    assert b[:, 0, 0, 0].tolist() == [9, 3]
    # files written before the weights existed load with weight 1
    z = dict(np.load(tmp_path / "d.npz"))
    z.pop("weights")
    np.savez(tmp_path / "old.npz", **z)
    assert FrameStore.load(tmp_path / "old.npz").weights == [1.0] * 10


def test_dagger_iteration_with_weights_and_bf16(tmp_path):
    from teacher.bc import BCConfig, FrameStore, run_dagger
    from teacher.train import _spaces_env, build_model, load_config

    cfg = load_config(overrides={"bev": TINY_BEV, "env": TINY_ENV, "n_steps": 64, "batch_size": 32})
    env = MultiTownEnv(TINY_ENV, {"blocked_s": 5.0}, TINY_BEV, vehicles=4, pedestrians=0)
    model = build_model(cfg, _spaces_env(env), verbose=0)
    before = [p.detach().clone() for p in model.policy.parameters()]
    bc = BCConfig(iterations=1, steps_per_iter=80, updates_per_iter=2, batch_size=16, brake_weight=3.0,
                  failure_weight=2.0, autocast_bf16=True, torch_threads=1, brake_lead_s=0.5,
                  label_median_ticks=5)
    state = run_dagger(model, env, bc, tmp_path, log=lambda _m: None)
    env.close()
    assert state["done_iterations"] == 1 and (tmp_path / "bc" / "iter_0.zip").is_file()
    assert any(not th.equal(a, b) for a, b in zip(model.policy.parameters(), before))
    assert all(th.isfinite(p).all() for p in model.policy.parameters())
    fs = FrameStore.load(tmp_path / "bc" / "data_0.npz")
    w, lab = np.asarray(fs.weights), np.asarray(fs.labels)
    assert set(np.unique(w)) <= {1.0, 2.0, 3.0, 6.0}
    assert (w[lab[:, 0] >= -0.2] != 3.0).all()  # weight 3 only where the expert brakes


def test_dagger_is_seeded_and_a_resumed_run_collects_what_an_uninterrupted_one_does(tmp_path):
    from teacher.bc import BCConfig, FrameStore, run_dagger
    from teacher.train import _spaces_env, build_model, load_config

    cfg = load_config(overrides={"bev": TINY_BEV, "env": TINY_ENV, "n_steps": 64, "batch_size": 32})

    def run(out, iterations: int, seed: int = 0):
        env = MultiTownEnv(TINY_ENV, {"blocked_s": 5.0}, TINY_BEV, vehicles=4, pedestrians=2)
        model = build_model(cfg, _spaces_env(env), verbose=0)
        bc = BCConfig(iterations=iterations, steps_per_iter=60, updates_per_iter=2, batch_size=8, beta0=0.5,
                      torch_threads=1, seed=seed)
        run_dagger(model, env, bc, out, log=lambda _m: None)
        env.close()
        return FrameStore.load(out / "bc" / f"data_{iterations - 1}.npz"), model

    def same(a, b) -> bool:
        return (a.bevs == b.bevs and np.array_equal(np.asarray(a.states), np.asarray(b.states))
                and np.array_equal(np.asarray(a.labels), np.asarray(b.labels)) and a.weights == b.weights)

    a, ma = run(tmp_path / "a", 2)
    b0, _ = run(tmp_path / "b", 1)
    assert not same(a, b0) and len(b0) < len(a)
    b, _ = run(tmp_path / "b", 2)  # resumed after iteration 0
    assert same(a, b)  # iteration 1 collected the same frames (resumed Adam starts fresh, the policy it drives does not)
    c, mc = run(tmp_path / "c", 2)
    assert same(a, c)
    assert all(th.equal(p, q) for p, q in zip(ma.policy.parameters(), mc.policy.parameters()))
    d, _ = run(tmp_path / "d", 1, seed=1)
    assert d.bevs != b0.bevs  # another seed, other episodes


def test_dagger_ema_is_the_policy_saved_and_driven_and_survives_a_resume(tmp_path, monkeypatch):
    import teacher.bc as bcmod
    from teacher.bc import BCConfig, FrameStore, run_dagger
    from teacher.train import _spaces_env, build_model, load_config

    with pytest.raises(ValueError, match="bc.ema_decay"):
        BCConfig(ema_decay=1.0)
    cfg = load_config(overrides={"bev": TINY_BEV, "env": TINY_ENV, "n_steps": 64, "batch_size": 32})
    steps: list[list[th.Tensor]] = []  # the raw weights after each update
    update = bcmod.bc_update

    def recording_update(policy, *a, **kw):
        out = update(policy, *a, **kw)
        steps.append([p.detach().clone() for p in policy.parameters()])
        return out

    monkeypatch.setattr(bcmod, "bc_update", recording_update)

    def run(out, iterations: int):
        env = MultiTownEnv(TINY_ENV, {"blocked_s": 5.0}, TINY_BEV, vehicles=4, pedestrians=2)
        model = build_model(cfg, _spaces_env(env), verbose=0)
        init = [p.detach().clone() for p in model.policy.parameters()]
        bc = BCConfig(iterations=iterations, steps_per_iter=60, updates_per_iter=2, batch_size=8, beta0=0.5,
                      torch_threads=1, ema_decay=0.5, lr=1e-2)
        run_dagger(model, env, bc, out, log=lambda _m: None)
        env.close()
        return init, model, FrameStore.load(out / "bc" / f"data_{iterations - 1}.npz")

    init, model, _ = run(tmp_path / "a", 1)
    w1, w2 = steps
    for p, i0, a, b in zip(model.policy.parameters(), init, w1, w2):  # 0.5 · (0.5 · init + 0.5 · w1) + 0.5 · w2
        assert th.allclose(p, 0.25 * i0 + 0.25 * a + 0.5 * b, atol=1e-6)
    assert not all(th.equal(p, q) for p, q in zip(model.policy.parameters(), w2))
    raw = th.load(tmp_path / "a" / "bc" / "raw_0.pt", weights_only=True)
    names = [n for n, _ in model.policy.named_parameters()]
    assert all(th.equal(raw[n], q) for n, q in zip(names, w2))  # Adam's weights, kept for a resume

    _, _, a = run(tmp_path / "b", 2)
    run(tmp_path / "c", 1)
    _, _, c = run(tmp_path / "c", 2)  # resumed: iteration 1 is driven by the same EMA
    assert a.bevs == c.bevs and np.array_equal(np.asarray(a.labels), np.asarray(c.labels))
    assert not (tmp_path / "c" / "bc" / "raw_0.pt").exists() and (tmp_path / "c" / "bc" / "raw_1.pt").is_file()
    assert not (tmp_path / "c" / "bc" / "data_0.npz").exists()


def test_time_budget_stops_ppo_and_the_run_is_recorded(tmp_path):
    import json

    from teacher.train import load_config, train

    over = {"bev": TINY_BEV, "env": TINY_ENV, "n_envs": 1, "n_steps": 32, "batch_size": 32, "n_epochs": 1,
            "n_timesteps": 5000, "bc": {"enabled": False},
            "train": {"vec_env": "dummy", "eval_freq": 0, "checkpoint_freq": 16, "time_budget_s": 0.5, "verbose": 0}}
    train(load_config(overrides=over), tmp_path / "run", log=lambda _m: None)
    from stable_baselines3 import PPO

    m = PPO.load(tmp_path / "run" / "final.zip", device="cpu")
    assert 0 < m.num_timesteps < 5000  # stopped by the budget, not by n_timesteps
    wall = json.loads((tmp_path / "run" / "wall.json").read_text())["elapsed_s"]
    assert wall >= 0.5
    run = json.loads((tmp_path / "run" / "run.json").read_text())
    assert len(run["sessions"]) == 1 and run["sessions"][0]["seed"] == 0


def test_lead_brakes_pulls_braking_forward_and_never_delays_a_start():
    from teacher.bc import BCConfig, lead_brakes

    acc = np.array([0.5, 0.5, 0.5, 0.5, -1.0, -1.0, 0.6, 0.6, 0.6, -0.3], np.float32)
    out = lead_brakes(acc, 2)
    # each label is the hardest braking of itself and the next 2 ticks (cut at the episode's end)
    assert out.tolist() == pytest.approx([0.5, 0.5, -1.0, -1.0, -1.0, -1.0, 0.6, -0.3, -0.3, -0.3])
    assert (out <= acc).all()  # only ever brakes earlier / harder
    assert out[6] == pytest.approx(0.6)  # the start after the stop is not delayed
    assert lead_brakes(acc, 0).tolist() == pytest.approx(acc.tolist())
    assert lead_brakes(np.zeros(0), 3).shape == (0,)
    with pytest.raises(ValueError, match="bc.brake_lead_s"):
        BCConfig(brake_lead_s=-0.5)
    with pytest.raises(ValueError, match="bc.brake_lead_s"):
        BCConfig.from_dict({"brake_lead_s": float("nan")})


def test_median_labels_removes_short_runs_and_keeps_a_brake_onset():
    from teacher.bc import BCConfig, median_labels

    # cruising with a one-tick full brake (a flickering forecast), then a sustained stop with a two-tick
    # "go" inside it, then the start
    acc = np.array([0.3, 0.3, -1.0, 0.3, 0.3, 0.3, -1.0, -1.0, -1.0, 0.6, 0.6, -1.0, -1.0, -1.0, 0.5, 0.5, 0.5], np.float32)
    out = median_labels(acc, 5)
    assert out[2] == pytest.approx(0.3)  # the spike is gone
    assert out[:6].tolist() == pytest.approx([0.3] * 6)
    assert out[6:14].tolist() == pytest.approx([-1.0] * 8)  # the onset stays at tick 6, the short go is filled
    assert out[14:].tolist() == pytest.approx([0.5] * 3)  # the start is not delayed
    assert median_labels(acc, 3)[9:11].tolist() == pytest.approx([0.6, 0.6])  # a window of 3 keeps 2-tick runs
    assert median_labels(acc, 1).tolist() == pytest.approx(acc.tolist())
    assert median_labels(np.zeros(0), 5).shape == (0,)
    # the episode's ends are padded with its first / last label: a brake in the last two ticks survives
    assert median_labels(np.array([0.4, 0.4, 0.4, -1.0, -1.0]), 5)[-2:].tolist() == pytest.approx([-1.0, -1.0])
    for bad in (0, 4, -3, 2.0, True):
        with pytest.raises(ValueError, match="bc.label_median_ticks"):
            BCConfig(label_median_ticks=bad)


class _ScriptedEnv:
    """A route of ``n`` ticks whose Roach wrapper reports a collision terminal at tick ``hit`` (and
    every tick after it, as an ongoing contact would); the base env ends the route at tick ``n``."""

    def __init__(self, hit: int, n: int, terminal: str = "collision") -> None:
        self.hit, self.n, self.t, self.terminal = hit, n, 0, terminal
        self.world = SimpleNamespace(dt=0.1, time=0.0, ego=SimpleNamespace(speed=2.0))

    def _obs(self):
        return {"bev": np.full((1, 2, 2), self.t, np.uint8), "state": np.zeros(6, np.float32)}

    def reset(self, seed=None):
        self.t = 0
        return self._obs(), {}

    def step(self, action):
        self.t += 1
        done = self.t >= self.n
        ev = SimpleNamespace(route_completed=done)
        reason = self.terminal if self.t >= self.hit else ("route_completed" if done else None)
        info = {"events": ev, "reason": reason, "route_completion": self.t / self.n}
        return self._obs(), 1.0, reason is not None, False, info


class _BrakingExpert:
    def set_world(self, w): ...
    def set_global_plan(self, *a): ...
    def run_step(self, _data, _t):
        return SimpleNamespace(throttle=0.0, steer=0.0, brake=1.0)


class _ThrottlePolicy:
    def predict(self, obs, deterministic=True):
        return np.array([0.5, 0.0], np.float32), None


@pytest.mark.parametrize("post_s, n_frames", [(0.0, 5), (0.3, 8), (2.0, 10)])
def test_policy_episodes_drive_on_after_a_collision(monkeypatch, post_s, n_frames):
    import tt_agents.sensor_interface as si
    from teacher.bc import BCConfig, FrameStore, collect

    monkeypatch.setattr(si, "global_plans", lambda _w: ((), ()))
    cfg = BCConfig(post_collision_s=post_s, failure_weight=4.0, failure_window_s=0.2, stationary_keep=1.0)
    store = FrameStore((1, 2, 2))
    stats = collect(_ScriptedEnv(hit=5, n=10), _ThrottlePolicy(), _BrakingExpert, 1, 0.0, cfg,
                    np.random.default_rng(0), store)
    # the collision is at the 5th tick; 0.3 s drives on 3 more, 2 s is cut where the route ends (tick 10)
    assert len(store) == n_frames and stats["post_collision_ticks"] == n_frames - 5
    assert stats["reasons"] == {"collision": 1}
    assert store.batch(np.arange(len(store)))[0][:, 0, 0, 0].tolist() == list(range(n_frames))
    ret = np.asarray(store.returns)
    assert (ret[:5] > 0).all() and (ret[5:] == 0).all()  # the MDP ends at the collision
    w = np.asarray(store.weights)
    assert w[:3].tolist() == [1.0] * 3 and (w[3:] == 4.0).all()  # the last 0.2 s and the drive-on
    assert np.asarray(store.labels)[:, 0].tolist() == pytest.approx([-1.0] * n_frames)  # expert-labelled
    # expert-driven episodes stop at the collision as before
    store2 = FrameStore((1, 2, 2))
    collect(_ScriptedEnv(hit=5, n=10), _ThrottlePolicy(), _BrakingExpert, 1, 1.0, cfg, np.random.default_rng(0), store2)
    assert len(store2) == 5
    with pytest.raises(ValueError, match="bc.post_collision_s"):
        BCConfig(post_collision_s=-1.0)


class _RedThenGoExpert:
    """Brakes for a red light on its first 4 labels, then asks to go."""

    def set_world(self, w): ...
    def set_global_plan(self, *a): ...
    def run_step(self, _data, _t):
        self.n = getattr(self, "n", 0) + 1
        self.debug = {"reason": "red_light" if self.n <= 4 else "speed_limit"}
        return SimpleNamespace(throttle=0.0 if self.n <= 4 else 0.6, steer=0.0, brake=1.0 if self.n <= 4 else 0.0)


def test_collection_reports_what_the_expert_did_while_a_policy_episode_stood_blocked(monkeypatch):
    import tt_agents.sensor_interface as si
    from teacher.bc import BCConfig, FrameStore, collect

    monkeypatch.setattr(si, "global_plans", lambda _w: ((), ()))
    cfg = BCConfig(blocked_s=0.6)  # the last 6 ticks of a blocked episode
    stats = collect(_ScriptedEnv(hit=9, n=20, terminal="blocked"), _ThrottlePolicy(), _RedThenGoExpert, 1, 0.0, cfg,
                    np.random.default_rng(0), FrameStore((1, 2, 2)))
    # ticks 4-9 of the 9: one red-light hold, then five "go"
    assert stats["reasons"] == {"blocked": 1} and stats["blocked_hold"] == {"red_light": 1, "go": 5}
    # expert-driven and non-blocked episodes add nothing
    for beta, terminal in ((1.0, "blocked"), (0.0, "collision")):
        stats = collect(_ScriptedEnv(hit=9, n=20, terminal=terminal), _ThrottlePolicy(), _RedThenGoExpert, 1, beta,
                        cfg, np.random.default_rng(0), FrameStore((1, 2, 2)))
        assert stats["blocked_hold"] == {}


@pytest.mark.parametrize("speed, n_start", [(0.0, 5), (0.4, 5), (2.0, 0)])
def test_standing_frames_labelled_go_weigh_start_weight(monkeypatch, speed, n_start):
    import tt_agents.sensor_interface as si
    from teacher.bc import BCConfig, FrameStore, collect

    monkeypatch.setattr(si, "global_plans", lambda _w: ((), ()))
    env = _ScriptedEnv(hit=9, n=20, terminal="route_completed")
    env.world.ego.speed = speed
    store = FrameStore((1, 2, 2))
    collect(env, _ThrottlePolicy(), _RedThenGoExpert, 1, 1.0, BCConfig(start_weight=5.0, stationary_keep=1.0),
            np.random.default_rng(0), store)
    # 4 red-light brakes, then 5 "go" labels: starts while the ego stands (< 0.5 m/s), cruising above
    assert np.asarray(store.weights).tolist() == [1.0] * 4 + [5.0] * n_start + [1.0] * (5 - n_start)
    for bad in (0.0, -1.0, float("inf"), True):
        with pytest.raises(ValueError, match="bc.start_weight"):
            BCConfig(start_weight=bad)


class _TurningExpert:
    """Cruises with the steer labels 0, 0.1, 0.29, 0.3, -0.3, -0.8, 1.0, 0.2, then 0."""

    STEERS = (0.0, 0.1, 0.29, 0.3, -0.3, -0.8, 1.0, 0.2)

    def set_world(self, w): ...
    def set_global_plan(self, *a): ...
    def run_step(self, _data, _t):
        self.n = getattr(self, "n", 0) + 1
        self.debug = {"reason": "speed_limit"}
        return SimpleNamespace(throttle=0.3, steer=self.STEERS[self.n - 1] if self.n <= 8 else 0.0, brake=0.0)


def test_frames_steering_at_least_turn_steer_weigh_turn_weight(monkeypatch):
    import tt_agents.sensor_interface as si
    from teacher.bc import BCConfig, FrameStore, collect

    monkeypatch.setattr(si, "global_plans", lambda _w: ((), ()))
    env = _ScriptedEnv(hit=9, n=10, terminal="route_completed")
    env.world.ego.speed = 3.0
    store = FrameStore((1, 2, 2))
    collect(env, _ThrottlePolicy(), _TurningExpert, 1, 1.0, BCConfig(turn_weight=4.0, turn_steer=0.3),
            np.random.default_rng(0), store)
    assert np.asarray(store.labels)[:8, 1].tolist() == pytest.approx(list(_TurningExpert.STEERS))
    # |steer| >= 0.3 (either side) weighs 4; 0.29 and below stay 1
    assert np.asarray(store.weights)[:8].tolist() == [1.0, 1.0, 1.0, 4.0, 4.0, 4.0, 4.0, 1.0]
    store = FrameStore((1, 2, 2))
    collect(_ScriptedEnv(hit=9, n=10, terminal="route_completed"), _ThrottlePolicy(), _TurningExpert, 1, 1.0,
            BCConfig(), np.random.default_rng(0), store)
    assert set(store.weights) == {1.0}  # off by default
    for name, bad in (("turn_weight", 0.0), ("turn_weight", float("nan")), ("turn_steer", 0.0), ("turn_steer", 1.5),
                      ("turn_steer", True)):
        with pytest.raises(ValueError, match=f"bc.{name}"):
            BCConfig(**{name: bad})


def test_autocast_bf16_auto_follows_the_cpu_and_bad_values_name_the_field(monkeypatch):
    import teacher.bc as bcmod

    for native in (True, False):
        monkeypatch.setattr(bcmod, "cpu_has_native_bf16", lambda native=native: native)
        assert bcmod.BCConfig(autocast_bf16="auto").use_bf16() is native
        assert bcmod.BCConfig(autocast_bf16=True).use_bf16() is True  # explicit values are kept
        assert bcmod.BCConfig(autocast_bf16=False).use_bf16() is False
    monkeypatch.undo()
    probes = [getattr(th.cpu, n, lambda: False)() for n in bcmod.NATIVE_BF16_PROBES]
    assert bcmod.cpu_has_native_bf16() is any(probes)
    for bad in ("yes", 1.5, None):
        with pytest.raises(ValueError, match="bc.autocast_bf16"):
            bcmod.BCConfig(autocast_bf16=bad)


class _ConflictExpert:
    """Brakes every tick; per tick it sets the ego speed and names its binding constraint like the
    autopilot's ``debug["reason"]``: moving for a speed limit (2 ticks), moving for a conflict (2),
    standing for a conflict (2), standing at a red light (4)."""

    PLAN = [(2.0, "speed_limit")] * 2 + [(2.0, "conflict_vehicle")] * 2 + [(0.0, "conflict_pedestrian")] * 2 \
        + [(0.0, "red_light")] * 4

    def __init__(self) -> None:
        self.t, self.debug = 0, {}

    def set_world(self, w):
        self.world = w

    def set_global_plan(self, *a): ...

    def run_step(self, _data, _t):
        speed, why = self.PLAN[min(self.t, len(self.PLAN) - 1)]
        self.world.ego.speed, self.debug = speed, {"reason": why}
        self.t += 1
        return SimpleNamespace(throttle=0.0, steer=0.0, brake=1.0)


@pytest.mark.parametrize("conflict_weight, conflict_keep, reasons, ticks, weights", [
    (5.0, 1.0, CONFLICT_REASONS, range(6), [3, 3, 5, 5, 5, 5]),  # weigh 5; standing ones kept, red lights thinned
    (2.0, 1.0, CONFLICT_REASONS, range(6), [3, 3, 3, 3, 2, 2]),  # max(brake_weight, conflict_weight), not the product
    (5.0, None, CONFLICT_REASONS, range(4), [3, 3, 5, 5]),  # conflict_keep None: standing ones thinned like the rest
    # only vehicle conflicts count: the standing pedestrian conflict is a plain standstill (thinned away)
    (5.0, 1.0, ("conflict_vehicle",), range(4), [3, 3, 5, 5]),
    (5.0, 1.0, ("conflict_pedestrian",), range(6), [3, 3, 3, 3, 5, 5]),  # moving vehicle conflicts: brake weight
])
def test_conflict_frames_are_weighted_and_kept(monkeypatch, conflict_weight, conflict_keep, reasons, ticks, weights):
    import tt_agents.sensor_interface as si
    from teacher.bc import BCConfig, FrameStore, collect

    monkeypatch.setattr(si, "global_plans", lambda _w: ((), ()))
    cfg = BCConfig(brake_weight=3.0, conflict_weight=conflict_weight, conflict_keep=conflict_keep,
                   stationary_keep=0.0, conflict_reasons=list(reasons))
    store = FrameStore((1, 2, 2))
    stats = collect(_ScriptedEnv(hit=100, n=10), _ThrottlePolicy(), _ConflictExpert, 1, 1.0, cfg,
                    np.random.default_rng(0), store)
    assert store.batch(np.arange(len(store)))[0][:, 0, 0, 0].tolist() == list(ticks)
    assert np.asarray(store.weights).tolist() == weights
    assert stats["conflict_frames"] == sum(1 for t in ticks if _ConflictExpert.PLAN[t][1] in reasons)
    for bad in ({"conflict_weight": 0.0}, {"conflict_weight": float("nan")}, {"conflict_keep": 1.5},
                {"stationary_keep": -0.1}, {"conflict_reasons": ["obstacle_vehicle"]},
                {"conflict_reasons": "conflict_vehicle"}, {"conflict_reasons": 3}):
        with pytest.raises(ValueError, match=f"bc.{next(iter(bad))}"):
            BCConfig(**bad)


def test_bc_learning_rate_decays_geometrically_to_lr_final():
    from teacher.bc import BCConfig, iteration_lr

    c = BCConfig(iterations=5, lr=3e-4, lr_final=3e-6)
    lrs = [iteration_lr(c, k) for k in range(5)]
    assert lrs[0] == pytest.approx(3e-4) and lrs[-1] == pytest.approx(3e-6)
    assert lrs[2] == pytest.approx(3e-5)  # geometric: the middle iteration is the geometric mean
    assert iteration_lr(BCConfig(iterations=5, lr=1e-4), 3) == 1e-4  # lr_final None: constant


def test_dagger_stops_when_the_next_iteration_would_overrun_the_budget(tmp_path):
    from teacher.bc import BCConfig, run_dagger
    from teacher.train import _spaces_env, build_model, load_config

    cfg = load_config(overrides={"bev": TINY_BEV, "env": TINY_ENV, "n_steps": 64, "batch_size": 32})
    env = MultiTownEnv(TINY_ENV, {"blocked_s": 5.0}, TINY_BEV, vehicles=4, pedestrians=0)
    model = build_model(cfg, _spaces_env(env), verbose=0)
    asked: list[float] = []
    bc = BCConfig(iterations=10, steps_per_iter=30, updates_per_iter=1, batch_size=8, lr=1e-3, lr_final=1e-5)
    state = run_dagger(model, env, bc, tmp_path, log=lambda _m: None,
                       out_of_time=lambda est: asked.append(est) or len(asked) > 2)
    env.close()
    assert state["done_iterations"] == 2 and state["stopped"] == "time_budget"
    h = state["history"]
    # each question carries the previous iteration's wall time (0 before the first)
    assert asked == [0.0, h[0]["wall_s"], h[1]["wall_s"]] and h[1]["wall_s"] > 0
    assert h[0]["lr"] == pytest.approx(1e-3) and h[1]["lr"] == pytest.approx(1e-3 * (1e-2) ** (1 / 9))
    assert not (tmp_path / "bc" / "iter_2.zip").exists()


def test_zero_ppo_timesteps_ships_the_last_dagger_iteration_as_final(tmp_path):
    from teacher.train import load_config, train

    over = {"bev": TINY_BEV, "env": TINY_ENV, "n_envs": 1, "n_steps": 32, "batch_size": 32, "n_timesteps": 0,
            "bc": {"iterations": 2, "steps_per_iter": 30, "updates_per_iter": 1, "batch_size": 8,
                   "anneal_updates": 0},
            "train": {"vec_env": "dummy", "eval_after_bc_iterations": False, "verbose": 0}}
    lines: list[str] = []
    train(load_config(overrides=over), tmp_path / "run", log=lines.append)
    assert any("[ppo] skipped: n_timesteps is 0" in m for m in lines)
    assert not (tmp_path / "run" / "checkpoints").exists()
    assert (tmp_path / "run" / "final.zip").read_bytes() == (tmp_path / "run" / "bc" / "iter_1.zip").read_bytes()
    with pytest.raises(ValueError, match="n_timesteps: 0 with bc.enabled false"):
        train(load_config(overrides={**over, "bc": {"enabled": False}}), tmp_path / "run2", log=lines.append)
    assert not (tmp_path / "run2").exists()  # refused before anything is written


def test_select_rescores_the_top_checkpoints_and_ship_takes_the_winner(tiny_model, tmp_path, monkeypatch):
    import csv
    import json
    import shutil

    import tt_envs.leaderboard.runner as runner
    from teacher.select import select_checkpoint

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

    monkeypatch.setattr(runner, "run_suite", fake_run_suite)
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

    from tt_cli.main import app

    res = CliRunner().invoke(app, ["teacher", "select", str(run), "--top", "1", "--average-last", "2"])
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
    from stable_baselines3 import PPO

    from teacher.checkpoint import load_teacher
    from teacher.select import average_checkpoints

    model, _v, path, _b = tiny_model
    a = PPO.load(path, device="cpu")
    with th.no_grad():
        for p in a.policy.parameters():
            p.add_(1.0)
    a.save(tmp_path / "a.zip")
    avg = load_teacher(average_checkpoints([path, tmp_path / "a.zip"], tmp_path / "avg.zip")).policy
    for (name, p0), p1 in zip(model.policy.state_dict().items(), avg.state_dict().values()):
        assert th.allclose(p1, p0 + 0.5, atol=1e-6), name
    assert load_teacher(tmp_path / "avg.zip").bev_spec == load_teacher(path).bev_spec  # teacher_meta kept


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

    from teacher.ship import sha256_of, ship

    _model, _venv, path, _ = tiny_model
    run = tmp_path / "run"
    run.mkdir()
    shutil.copyfile(path, run / "best.zip")
    (run / "wall.json").write_text(json.dumps({"elapsed_s": 123.4}))
    (run / "run.json").write_text(json.dumps({"sessions": [{"command": "thinktwice teacher train", "commit": "abc", "seed": 0}]}))
    ev = _fake_eval(tmp_path / "ev", run / "best.zip")
    dest = tmp_path / "pkg" / "roach.zip"
    prov = ship(run, [ev], dest=dest)
    assert dest.is_file() and sha256_of(dest) == prov["sha256"] == sha256_of(path)
    saved = json.loads((tmp_path / "pkg" / "roach.provenance.json").read_text())
    assert saved["training"]["wall_time_s"] == 123.4 and saved["training"]["commits"] == ["abc"]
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

    from teacher.ship import MAX_SHIPPED_BYTES, PACKAGED_CHECKPOINT, PACKAGED_PROVENANCE, sha256_of
    from tt_agents.registry import load_agent

    assert PACKAGED_CHECKPOINT.is_file() and PACKAGED_PROVENANCE.is_file()
    assert PACKAGED_CHECKPOINT.stat().st_size <= MAX_SHIPPED_BYTES
    prov = json.loads(PACKAGED_PROVENANCE.read_text())
    assert prov["sha256"] == sha256_of(PACKAGED_CHECKPOINT)
    assert prov["training"]["commands"] and prov["training"]["commits"] and prov["training"]["wall_time_s"] > 0
    assert prov["training"]["seed"] is not None
    suites = {r["suite"] for r in prov["evaluation"]}
    assert "town05_long" in suites
    world, _controls = _drive_roach(load_agent("roach", None), vehicles=5, ticks=60)
    assert world.ego.speed > 0.5  # the trained teacher drives off on an empty-ish road


def test_suite_episodes_reset_the_world_once_with_their_scenarios(monkeypatch):
    from tt_envs.world import World

    calls = []
    orig = World.reset
    monkeypatch.setattr(World, "reset", lambda self, *a, **k: (calls.append(k.get("scenarios")), orig(self, *a, **k))[1])
    env = MultiTownEnv({**TINY_ENV, "suite_share": 1.0}, None, TINY_BEV)
    calls.clear()  # building the env may reset its world once
    obs, _info = env.reset(seed=3)
    assert len(calls) == 1 and calls[0]  # one reset, and it placed the route's scenarios
    assert env.world.scenario_manager is not None and obs["bev"].shape == (15, 48, 48)


def test_teacher_bev_pedestrian_min_side_is_configurable():
    """None keeps SPEC's 0.8 m (2 px at 2.5 px/m); 1.6 m (Roach's code) draws a 0.3 m pedestrian 4 px wide."""
    from teacher.bev import TeacherBevSpec
    from tt_envs.sensors.bev import BevRenderer, rasterize_static_layers

    ego, yaw = np.array([10.0, 20.0]), 0.0
    sizes = {}
    for side in (None, 1.6):
        spec = TeacherBevSpec.from_dict({"pedestrian_min_side_m": side})
        assert TeacherBevSpec.from_dict(spec.as_dict()) == spec
        cfg = spec.bev_config()
        assert cfg.pedestrian_min_side_m == (0.8 if side is None else 1.6)
        static = rasterize_static_layers([], [], [], (-50.0, -40.0, 70.0, 80.0), cfg.pixels_per_meter)
        ped = np.array([[ego[0] + 8.0, ego[1], yaw, 0.3, 0.3]])
        bev = BevRenderer(cfg, static).render(ego, yaw, None, [None] * 4, [None, None, None, ped], [None] * 4, [None] * 4)
        rows, cols = np.nonzero(bev[cfg.channel_pedestrians + 3])
        sizes[side] = (rows.max() - rows.min() + 1, cols.max() - cols.min() + 1)
    assert all(2 <= v <= 3 for v in sizes[None]) and all(4 <= v <= 5 for v in sizes[1.6]), sizes


def test_expert_sees_bev_gives_the_expert_the_rasters_field_of_view():
    from teacher.bc import BCConfig, expert_config_of
    from teacher.bev import TeacherBevSpec

    assert TeacherBevSpec().field_of_view_m() == pytest.approx((30.4, 8.0, 19.2))  # 96 px at 2.5 px/m, ego 8 m up
    assert TeacherBevSpec(size_px=192, pixels_per_meter=5.0).field_of_view_m() == pytest.approx((30.4, 8.0, 19.2))

    class _Env:
        bev_spec = TeacherBevSpec(size_px=64, pixels_per_meter=2.0)  # ego 16 px up: 24 m ahead, 8 behind, 16 wide

    base = {"max_speed": 6.0}
    assert expert_config_of(BCConfig(expert_config=base), _Env()) == base
    got = expert_config_of(BCConfig(expert_config=base, expert_sees_bev=True), _Env())
    assert got == {"max_speed": 6.0, "perception_box": pytest.approx([24.0, 8.0, 16.0])}
    assert base == {"max_speed": 6.0}  # the config is not modified
    with pytest.raises(ValueError, match="expert_sees_bev"):
        expert_config_of(BCConfig(expert_config={"perception_box": [1, 1, 1]}, expert_sees_bev=True), _Env())


def test_anneal_lr_is_a_half_cosine_between_the_rates():
    from teacher.bc import anneal_lr

    lrs = [anneal_lr(1e-3, 1e-5, 5, u) for u in range(5)]
    assert lrs[0] == pytest.approx(1e-3) and lrs[-1] == pytest.approx(1e-5)
    assert lrs[2] == pytest.approx(0.5 * (1e-3 + 1e-5))  # the midpoint of a half cosine is the mean
    assert all(a > b for a, b in zip(lrs, lrs[1:]))
    assert anneal_lr(1e-3, 1e-5, 1, 0) == pytest.approx(1e-5)


def test_dagger_anneal_reserves_its_time_runs_once_and_feeds_final(tmp_path, monkeypatch):
    import teacher.bc as bcmod
    from teacher.bc import ANNEAL_TIME_MARGIN, BCConfig, anneal_estimate_s, run_dagger
    from teacher.train import _spaces_env, build_model, load_config

    for bad in ({"anneal_updates": -1}, {"anneal_updates": 2.5}, {"anneal_lr_final": 0.0},
                {"anneal_updates": 3, "ema_decay": 0.5}):
        with pytest.raises(ValueError, match=f"bc.{next(iter(bad))}"):
            BCConfig(**bad)
    rec = {"train_s": 10.0, "updates": 5, "collect_s": 4.0, "wall_s": 17.0}
    assert anneal_estimate_s(BCConfig(anneal_updates=20), [rec]) == pytest.approx(ANNEAL_TIME_MARGIN * (20 * 2.0 + 3.0))
    assert anneal_estimate_s(BCConfig(), [rec]) == 0.0 and anneal_estimate_s(BCConfig(anneal_updates=20), []) == 0.0

    lrs: list[float] = []
    update = bcmod.bc_update

    def recording_update(policy, optimizer, *a, **kw):
        lrs.append(optimizer.param_groups[0]["lr"])
        return update(policy, optimizer, *a, **kw)

    monkeypatch.setattr(bcmod, "bc_update", recording_update)
    cfg = load_config(overrides={"bev": TINY_BEV, "env": TINY_ENV, "n_steps": 64, "batch_size": 32})
    env = MultiTownEnv(TINY_ENV, {"blocked_s": 5.0}, TINY_BEV, vehicles=4, pedestrians=0)
    model = build_model(cfg, _spaces_env(env), verbose=0)
    bc = BCConfig(iterations=3, steps_per_iter=30, updates_per_iter=2, batch_size=8, lr=1e-3, lr_final=1e-4,
                  anneal_updates=3, anneal_lr_final=1e-6, torch_threads=1)
    asked: list[float] = []
    seen: list[Path] = []
    state = run_dagger(model, env, bc, tmp_path, log=lambda _m: None,
                       out_of_time=lambda est: asked.append(est) or len(asked) == 3,
                       after_anneal=lambda p, m: seen.append(p) or {"ds": 1.0})
    h = state["history"]
    assert state["done_iterations"] == 2 and state["stopped"] == "time_budget"
    # the question before iteration 1 carried iteration 0's wall time plus the anneal's estimate
    assert asked[1] == pytest.approx(h[0]["wall_s"] + anneal_estimate_s(bc, h[:1]))
    assert asked[3] == pytest.approx(anneal_estimate_s(bc, h))  # then the anneal's own question
    a = state["anneal"]
    assert a["from_iteration"] == 1 and a["updates"] == 3 and a["ds"] == 1.0
    assert lrs[-3:] == pytest.approx([h[1]["lr"], 0.5 * (h[1]["lr"] + 1e-6), 1e-6])
    assert seen == [tmp_path / "bc" / "anneal.zip"] and seen[0].is_file()
    n_updates = len(lrs)
    # a resume with the budget spent neither iterates nor anneals again, and leaves the policy holding
    # the anneal's weights (what PPO warm-starts from), not iteration 1's that the resume loads first
    from stable_baselines3.common.save_util import load_from_zip_file

    th.manual_seed(1)
    for p in model.policy.parameters():
        p.data.normal_()
    state2 = run_dagger(model, env, bc, tmp_path, log=lambda _m: None, out_of_time=lambda est: True)
    assert state2["anneal"] == a and len(lrs) == n_updates
    annealed = load_from_zip_file(str(seen[0]), device="cpu", print_system_info=False)[1]["policy"]
    last_iter = load_from_zip_file(str(tmp_path / "bc" / "iter_1.zip"), device="cpu", print_system_info=False)[1]["policy"]
    now = model.policy.state_dict()
    assert all(th.equal(now[k], annealed[k]) for k in annealed)
    assert not all(th.equal(now[k], last_iter[k]) for k in last_iter)
    # with budget left, too: the warm start ended with its anneal
    state3 = run_dagger(model, env, bc, tmp_path, log=lambda _m: None, out_of_time=lambda est: False)
    env.close()
    assert state3["done_iterations"] == 2 and state3["anneal"] == a and len(lrs) == n_updates


def test_train_ships_the_anneal_as_final(tmp_path):
    from teacher.train import load_config, train

    over = {"bev": TINY_BEV, "env": TINY_ENV, "n_envs": 1, "n_steps": 32, "batch_size": 32, "n_timesteps": 0,
            "bc": {"iterations": 1, "steps_per_iter": 30, "updates_per_iter": 1, "batch_size": 8, "anneal_updates": 2},
            "train": {"vec_env": "dummy", "eval_after_bc_iterations": False, "verbose": 0}}
    train(load_config(overrides=over), tmp_path / "run", log=lambda _m: None)
    run = tmp_path / "run"
    assert (run / "final.zip").read_bytes() == (run / "bc" / "anneal.zip").read_bytes()
    assert (run / "final.zip").read_bytes() != (run / "bc" / "iter_0.zip").read_bytes()
