"""The registered Gymnasium envs: API checks, errors, determinism, BEV geometry in the live env."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env

import tt_envs  # noqa: F401
from tt_envs import constants as C
from tt_envs.geometry import points_in_boxes
from tt_envs.world import World, WorldConfig

ENV_IDS = ["ThinkTwice-Privileged-v0", "ThinkTwice-Route-v0"]
SMALL = dict(town="town01", vehicles=10, pedestrians=5, route_length=(150.0, 300.0))


# The checkers' advice that our spaces take on purpose: unbounded measurements (GNSS, speed) are
# Box(-inf, inf); the action is CARLA's (throttle and brake in [0, 1]); Route-v0's sensors are nested
# like the leaderboard's (SB3 takes them through tt_envs.wrappers.FlattenSensors, tested there).
@pytest.mark.filterwarnings("ignore:.*Box observation space (minimum|maximum) value is:UserWarning")
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_gymnasium_check_env(env_id):
    env = gym.make(env_id, **SMALL)
    gym_check_env(env.unwrapped, skip_render_check=True)


@pytest.mark.filterwarnings("ignore:We recommend you to use a symmetric and normalized Box action space:UserWarning")
@pytest.mark.filterwarnings("ignore:Nested observation spaces are not supported:UserWarning")
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_sb3_check_env(env_id):
    from stable_baselines3.common.env_checker import check_env

    env = gym.make(env_id, **SMALL)
    check_env(env.unwrapped, warn=True)


def test_render_rgb_array():
    env = gym.make("ThinkTwice-Privileged-v0", render_mode="rgb_array", **SMALL)
    env.reset(seed=0)
    img = env.render()
    assert img.dtype == np.uint8 and img.ndim == 3 and img.shape[2] == 3
    assert img.std() > 0  # a drawn scene, not a blank frame


def test_nan_action_raises():
    env = gym.make("ThinkTwice-Privileged-v0", **SMALL)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan, 0.0, 0.0], np.float32))
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([0.0, np.inf, 0.0], np.float32))


def test_out_of_range_action_is_clipped():
    env = gym.make("ThinkTwice-Privileged-v0", **SMALL).unwrapped
    env.reset(seed=0)
    env.step(np.array([3.0, -7.0, -1.0], np.float32))
    assert env.world.control.tolist() == [1.0, -1.0, 0.0]


def test_unknown_town_and_key_are_named():
    with pytest.raises(ValueError, match="town99"):
        gym.make("ThinkTwice-Privileged-v0", town="town99")
    with pytest.raises(ValueError, match="trafic"):
        gym.make("ThinkTwice-Privileged-v0", trafic=3)
    with pytest.raises(ValueError, match="tick_hz"):
        gym.make("ThinkTwice-Privileged-v0", tick_hz=0)
    with pytest.raises(ValueError, match=r"WorldConfig\.rules\.stop_lookahed_m: unknown key"):
        gym.make("ThinkTwice-Privileged-v0", rules={"stop_lookahed_m": 10.0})
    with pytest.raises(ValueError, match=r"WorldConfig\.rules\.route_window: .*\(got 0\)"):
        gym.make("ThinkTwice-Privileged-v0", rules={"route_window": 0})


def test_rules_keyword_reaches_the_world():
    env = gym.make("ThinkTwice-Privileged-v0", **SMALL, rules={"outside_lane_margin_m": 0.5, "penalties": {"stop_sign": 1.0}})
    rules = env.unwrapped.world.config.rules
    assert rules.outside_lane_margin_m == 0.5 and rules.penalties.stop_sign == 1.0 and rules.route_window == 3


def _rollout(seed: int, n: int = 60):
    env = gym.make("ThinkTwice-Privileged-v0", **SMALL)
    obs, _ = env.reset(seed=seed)
    out = [obs]
    events = []
    for k in range(n):
        obs, r, term, trunc, info = env.step(np.array([0.6, 0.1 * np.sin(k / 5), 0.0], np.float32))
        out.append(obs)
        events.append(info["events"].as_dict())
    return out, events


def test_same_seed_same_episode_bit_for_bit():
    a, ea = _rollout(3)
    b, eb = _rollout(3)
    for oa, ob in zip(a, b):
        for k in oa:
            assert np.array_equal(np.asarray(oa[k]), np.asarray(ob[k])), k
    assert ea == eb
    c, _ = _rollout(4)
    assert not np.array_equal(a[-1]["bev"], c[-1]["bev"])


def test_bev_vehicle_ten_metres_ahead_is_fifty_pixels_up():
    env = gym.make("ThinkTwice-Privileged-v0", town="town06", vehicles=1, pedestrians=0, route_length=(300.0, 600.0)).unwrapped
    env.reset(seed=1)
    w = env.world
    e = w.ego
    fwd = np.array([np.cos(e.yaw), np.sin(e.yaw)])
    f = w.fleet
    proj = w.cmap.project((np.array([e.x, e.y]) + 10.0 * fwd)[None], np.array([e.yaw]))
    f.lane[:] = proj.lane
    f.s[:] = proj.s
    f.v[:] = 0.0
    f._update_pose()
    w._push_history()
    bev = w.render_bev()
    ch = bev[3 + 3]  # vehicles, history slot "now"
    rows, cols = np.nonzero(ch)
    ego_row = w.bev_config.height - 1 - C.BEV_EGO_FROM_BOTTOM_PX
    # the box centre along the true lane offset: forward distance projected on the ego axis
    d_fwd = float(np.dot(f.xy[0] - [e.x, e.y], fwd))
    assert abs(d_fwd - 10.0) < 0.2
    assert abs((ego_row - rows.mean()) - d_fwd * C.BEV_PIXELS_PER_METER) < 1.5


def test_route_reset_option_and_timeout():
    env = gym.make("ThinkTwice-Privileged-v0", **SMALL).unwrapped
    env.reset(seed=0)
    r = env.world.route
    kp = r.xy[[0, len(r.xy) // 2, -1]]
    env.reset(seed=1, options={"route": kp})
    assert abs(env.world.route.length - r.length) < 0.02 * r.length
    assert env.world.timeout_s == float(int(0.8 * env.world.route.length + 5.0))
    with pytest.raises(ValueError, match="unknown key"):
        env.reset(options={"rout": kp})


def test_parallel_equals_serial():
    """AsyncVectorEnv workers (separate processes) reproduce the serial episodes bit for bit."""
    fns = [lambda: gym.make("ThinkTwice-Privileged-v0", **SMALL) for _ in range(2)]
    venv = gym.vector.AsyncVectorEnv(fns)
    try:
        obs_p, _ = venv.reset(seed=[11, 12])
        act = np.array([[0.5, 0.05, 0.0], [0.3, -0.05, 0.0]], np.float32)
        for _ in range(20):
            obs_p, *_ = venv.step(act)
    finally:
        venv.close()
    for i, seed in enumerate((11, 12)):
        env = gym.make("ThinkTwice-Privileged-v0", **SMALL)
        obs, _ = env.reset(seed=seed)
        for _ in range(20):
            obs, *_ = env.step(act[i])
        assert np.array_equal(obs["bev"], obs_p["bev"][i])
        assert np.array_equal(obs["state"], obs_p["state"][i])


def test_stop_sign_completed_when_the_ego_stops_in_the_trigger_area():
    """A stop made inside the trigger area counts even though the 20 m look-ahead left the area
    long before (CARLA checks every 1 m look-ahead point, not only the farthest)."""
    w = World(WorldConfig(town="town01", vehicles=0, pedestrians=0))
    m = w.cmap
    a = int(np.nonzero(m.approach_control == 2)[0][0])
    line = m.approach_stop_line[a]
    d = m.approach_direction[a]
    lane_mid = line[0] + (line[1] - line[0]) / (2 * max(1, len(m.layout.approaches[a].lanes)))
    w.reset(0, route_keypoints=np.stack([lane_mid - d * 60.0, lane_mid + d * 30.0]))
    r = w.route
    box = m.approach_trigger_box[a][None]
    inside = points_in_boxes(r.xy, box)[:, 0]
    stop_i = int(np.nonzero(inside)[0][len(np.nonzero(inside)[0]) // 2])
    passes = []
    for i in range(0, min(len(r.xy) - 1, stop_i + 40)):
        hold = i == stop_i
        for _ in range(5 if hold else 1):
            w.ego.reset(float(r.xy[i, 0]), float(r.xy[i, 1]), float(r.yaw[i]), 0.0 if hold else 5.0)
            ev = w.step(0.0, 0.0, 1.0 if hold else 0.0)
            passes += ev.stop_signs
    assert [p.approach for p in passes] == [a]
    assert passes[0].stopped is True
