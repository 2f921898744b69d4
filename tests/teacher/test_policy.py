"""teacher.policy: RoachPolicy under SB3 PPO, the feature export, channels-last batches, the state mask."""

from __future__ import annotations

import numpy as np
import pytest
import torch as th

from teacher.policy import conv_output_shapes, default_convs, export_features


def test_policy_learns_under_sb3_ppo(tiny_model):
    model, venv, _path, before = tiny_model
    assert model.num_timesteps >= 256
    after = list(model.policy.parameters())
    assert all(th.isfinite(p).all() for p in after)
    assert any(not th.equal(a, b) for a, b in zip(after, before))  # PPO updated the network
    shapes = model.policy.features_extractor.map_shapes
    assert shapes[2:] == [(32, 21, 21), (64, 10, 10), (128, 4, 4), (256, 2, 2)]  # Roach's maps 3-6
    assert model.policy.features_extractor.features_dim == 256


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
