"""Roach's actor-critic as a stable-baselines3 policy, and the batched feature export.

Network (SPEC §7, sizes configurable)::

    bev (15, H, W) uint8 /255 ─ 6 convs (no padding, ReLU) ─ flatten ─┐
    state (6,) ─ MLP 6→256→256 (ReLU) ─────────────────────────────────┴─ (flat+256)→512→256 (ReLU) = feature
    feature ─ [256, 256] ReLU ─ Linear → softplus → Beta α, β of (acc, steer)
    feature ─ [256, 256] ReLU ─ Linear → value

``convs`` is a list of ``(out_channels, kernel, stride)``. :data:`ROACH_CONVS` is Roach's stack for its
192×192 raster; :data:`CPU_CONVS_96` is the default for the 96×96 teacher raster: the first conv
(k5 s2) gives 46², a k2 s1 conv gives 45², and convs 3–6 are Roach's, so maps 3–6 (the ones
ThinkTwice distills: 32×21², 64×10², 128×4², 256×2²) have exactly Roach's shapes at ~¼ of the cost.

:func:`export_features` returns, for a batch of BEVs + states, the action (Beta mode or a sample),
the value, α, β, the 256-d feature and the 6 conv maps (the distillation targets of SPEC §7).
"""

from __future__ import annotations

from functools import partial

from collections.abc import Sequence
from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from torch import nn

from teacher.distributions import BetaDistribution

__all__ = [
    "ROACH_CONVS",
    "CPU_CONVS_96",
    "RoachFeatures",
    "RoachPolicy",
    "export_features",
    "conv_output_shapes",
    "default_convs",
    "CHANNELS_LAST_MIN_BATCH",
    "to_conv_layout",
]

#: Roach's conv stack for 192×192 (maps 94², 45², 21², 10², 4², 2²).
ROACH_CONVS: list[tuple[int, int, int]] = [(8, 5, 2), (16, 5, 2), (32, 5, 2), (64, 3, 2), (128, 3, 2), (256, 3, 1)]
#: The CPU stack for 96×96 (maps 46², 45², 21², 10², 4², 2²: maps 3–6 identical to Roach's).
CPU_CONVS_96: list[tuple[int, int, int]] = [(8, 5, 2), (16, 2, 1), (32, 5, 2), (64, 3, 2), (128, 3, 2), (256, 3, 1)]


#: Batches of at least this many BEVs reach the convs in channels-last (NHWC) memory. On the 2-core CPU,
#: oneDNN's conv forward + backward at batch 256 ran ~1.8x faster on NHWC than on NCHW tensors (a BC update
#: 1.20 -> ~0.7 s, ``perf/bench_teacher_update.py``), but a batch of 1-2 (the rollouts') ran ~1 ms slower,
#: so small batches stay NCHW. The values are the same either way, up to float rounding.
CHANNELS_LAST_MIN_BATCH = 16


def to_conv_layout(bev: th.Tensor) -> th.Tensor:
    """``bev`` (N, C, H, W) in channels-last memory when N ≥ :data:`CHANNELS_LAST_MIN_BATCH`, else as given.

    Meant for the uint8 frames, before the /255: that copy is 4x smaller than the float one, and
    ``.float()`` and the division keep the layout."""
    if bev.dim() == 4 and bev.shape[0] >= CHANNELS_LAST_MIN_BATCH:
        return bev.contiguous(memory_format=th.channels_last)
    return bev


def conv_output_shapes(in_channels: int, size: int, convs: Sequence[Sequence[int]]) -> list[tuple[int, int, int]]:
    """(C, H, W) of every conv map for a square input (valid convolutions)."""
    out, s = [], int(size)
    for c, k, st in convs:
        s = (s - int(k)) // int(st) + 1
        if s < 1:
            raise ValueError(f"convs: conv (out={c}, k={k}, s={st}) leaves no pixels for a {size}px input")
        out.append((int(c), s, s))
    return out


def default_convs(size: int) -> list[tuple[int, int, int]]:
    """Roach's stack at 192 px; otherwise a first conv (smallest stride, then kernel, with
    k ≥ stride) that gives a 46² map, then ``16 k2 s1`` (45²) and Roach's convs 3–6, so maps 3–6 keep
    Roach's shapes (96 px: k5 s2 = :data:`CPU_CONVS_96`; 48 px: k3 s1). Other sizes need ``convs``."""
    if size == 192:
        return list(ROACH_CONVS)
    for st in (1, 2, 3, 4):
        for k in range(max(st, 2), 4 * st + 2):
            if (size - k) // st + 1 == 46:
                return [(8, k, st)] + list(CPU_CONVS_96[1:])
    raise ValueError(f"convs: no default conv stack for a {size}px BEV; give policy.convs explicitly")


class RoachFeatures(BaseFeaturesExtractor):
    """The 256-d Roach feature from ``{"bev", "state"}`` (bev already /255 by SB3's preprocessing)."""

    def __init__(
        self,
        observation_space: spaces.Dict,
        convs: Sequence[Sequence[int]] | None = None,
        state_hidden: Sequence[int] = (256, 256),
        fc_hidden: Sequence[int] = (512, 256),
        bev_key: str = "bev",
        state_key: str = "state",
        state_mask: Sequence[float] | None = None,
    ) -> None:
        bev_space = observation_space[bev_key]
        state_space = observation_space[state_key]
        c_in, h, w = bev_space.shape
        if h != w:
            raise ValueError(f"RoachFeatures: square BEV expected, got {bev_space.shape}")
        convs = [tuple(int(v) for v in c) for c in (convs if convs is not None else default_convs(h))]
        if len(convs) == 0:
            raise ValueError("RoachFeatures: need at least one conv")
        fc_hidden = [int(v) for v in fc_hidden]
        super().__init__(observation_space, features_dim=fc_hidden[-1])
        self.bev_key, self.state_key = bev_key, state_key
        self.conv_specs = convs
        self.map_shapes = conv_output_shapes(c_in, h, convs)
        layers, c = [], c_in
        for out_c, k, st in convs:
            layers.append(nn.Conv2d(c, out_c, kernel_size=k, stride=st))
            c = out_c
        self.convs = nn.ModuleList(layers)
        self.act = nn.ReLU()
        n_flat = int(np.prod(self.map_shapes[-1]))
        mlp: list[nn.Module] = []
        d = int(np.prod(state_space.shape))
        for hdim in state_hidden:
            mlp += [nn.Linear(d, int(hdim)), nn.ReLU()]
            d = int(hdim)
        self.state_mlp = nn.Sequential(*mlp) if mlp else nn.Identity()
        # optional fixed mask on the state (e.g. [0, 1, 0, 1, 1, 1] hides the previous throttle and
        # brake: the copycat cure of the behaviour-cloned teacher); not a parameter, not saved
        n_state = int(np.prod(state_space.shape))
        if state_mask is not None and len(state_mask) != n_state:
            raise ValueError(f"state_mask: need {n_state} values, got {len(state_mask)}")
        self.state_mask = [float(v) for v in state_mask] if state_mask is not None else None
        self.register_buffer("_state_mask", th.tensor(self.state_mask if state_mask is not None else [1.0] * n_state,
                                                      dtype=th.float32), persistent=False)
        fc: list[nn.Module] = []
        d = n_flat + d
        for hdim in fc_hidden:
            fc += [nn.Linear(d, hdim), nn.ReLU()]
            d = hdim
        self.fc = nn.Sequential(*fc)

    def conv_maps(self, bev: th.Tensor) -> list[th.Tensor]:
        """The 6 post-ReLU conv maps of a (N, 15, H, W) float BEV in [0, 1]."""
        maps, x = [], bev
        for conv in self.convs:
            x = self.act(conv(x))
            maps.append(x)
        return maps

    def fuse(self, last_map: th.Tensor, state: th.Tensor) -> th.Tensor:
        return self.fc(th.cat([th.flatten(last_map, 1), self.state_mlp(th.flatten(state, 1) * self._state_mask)], dim=1))

    def forward(self, observations: dict[str, th.Tensor]) -> th.Tensor:
        return self.fuse(self.conv_maps(observations[self.bev_key])[-1], observations[self.state_key])


class RoachPolicy(ActorCriticPolicy):
    """Actor-critic with :class:`RoachFeatures` and a :class:`BetaDistribution` over (acc, steer).

    Extra keywords: ``min_concentration`` (floor added to softplus α, β) and ``dist_init`` (initial
    (α, β) per action dimension, through the head's bias).
    """

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Space,
        lr_schedule,
        net_arch: Any = None,
        activation_fn: type[nn.Module] = nn.ReLU,
        features_extractor_class: type[BaseFeaturesExtractor] = RoachFeatures,
        features_extractor_kwargs: dict[str, Any] | None = None,
        min_concentration: float = 1e-3,
        dist_init: Sequence[Sequence[float]] | None = ((1.0, 2.5), (1.0, 1.0)),
        **kwargs: Any,
    ) -> None:
        if not isinstance(action_space, spaces.Box) or len(action_space.shape) != 1:
            raise ValueError(f"RoachPolicy: needs a 1-d Box action space, got {action_space}")
        lo, hi = np.unique(action_space.low), np.unique(action_space.high)
        if len(lo) != 1 or len(hi) != 1:
            raise ValueError("RoachPolicy: every action dimension must share the same [low, high]")
        self.min_concentration = float(min_concentration)
        self.dist_init = [list(map(float, p)) for p in dist_init] if dist_init is not None else None
        self._beta_range = (float(lo[0]), float(hi[0]))
        if net_arch is None:
            net_arch = dict(pi=[256, 256], vf=[256, 256])
        for k in ("use_sde", "squash_output"):
            if kwargs.get(k):
                raise ValueError(f"RoachPolicy: {k}=True is not supported (Beta actions)")
        super().__init__(
            observation_space,
            action_space,
            lr_schedule,
            net_arch=net_arch,
            activation_fn=activation_fn,
            features_extractor_class=features_extractor_class,
            features_extractor_kwargs=features_extractor_kwargs,
            **kwargs,
        )

    def _build(self, lr_schedule) -> None:
        low, high = self._beta_range
        self.action_dist = BetaDistribution(
            int(self.action_space.shape[0]), low, high, self.min_concentration, self.dist_init
        )
        self._build_mlp_extractor()
        self.action_net = self.action_dist.proba_distribution_net(self.mlp_extractor.latent_dim_pi)
        self.value_net = nn.Linear(self.mlp_extractor.latent_dim_vf, 1)
        if self.ortho_init:
            module_gains = {
                self.features_extractor: np.sqrt(2),
                self.mlp_extractor: np.sqrt(2),
                self.action_net: 0.01,
                self.value_net: 1,
            }
            for module, gain in module_gains.items():
                module.apply(partial(self.init_weights, gain=gain))
        self.action_net.reset_bias()
        self.optimizer = self.optimizer_class(self.parameters(), lr=lr_schedule(1), **self.optimizer_kwargs)

    def extract_features(self, obs, features_extractor: BaseFeaturesExtractor | None = None):  # type: ignore[override]
        """SB3's preprocessing (/255) and features, with large BEV batches in channels-last memory first."""
        key = getattr(self.features_extractor, "bev_key", "bev")
        if isinstance(obs, dict) and key in obs:
            obs = {**obs, key: to_conv_layout(obs[key])}
        return super().extract_features(obs, features_extractor)

    def _get_action_dist_from_latent(self, latent_pi: th.Tensor) -> BetaDistribution:
        alpha, beta = self.action_net(latent_pi)
        return self.action_dist.proba_distribution(alpha, beta)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(min_concentration=self.min_concentration, dist_init=self.dist_init)
        return data

    # --- export ---------------------------------------------------------------------------------
    def forward_all(self, bev: th.Tensor, state: th.Tensor, deterministic: bool = True) -> dict[str, Any]:
        """Everything for float tensors ``bev`` (N, 15, H, W) in [0, 1] and ``state`` (N, 6)."""
        fe: RoachFeatures = self.features_extractor  # type: ignore[assignment]
        maps = fe.conv_maps(bev)
        feature = fe.fuse(maps[-1], state)
        latent_pi, latent_vf = self.mlp_extractor(feature)
        dist = self._get_action_dist_from_latent(latent_pi)
        action = dist.get_actions(deterministic=deterministic)
        return {
            "action": action,
            "value": self.value_net(latent_vf).squeeze(-1),
            "alpha": dist.alpha,
            "beta": dist.beta,
            "feature": feature,
            "maps": maps,
            "log_prob": dist.log_prob(action),
            "entropy": dist.entropy(),
        }


def _policy_of(model_or_policy) -> RoachPolicy:
    pol = getattr(model_or_policy, "policy", model_or_policy)
    if not isinstance(pol, RoachPolicy):
        raise TypeError(f"export_features: expected a RoachPolicy or a PPO model with one, got {type(pol).__name__}")
    return pol


@th.no_grad()
def export_features(
    model_or_policy,
    bev: np.ndarray | th.Tensor,
    state: np.ndarray | th.Tensor,
    *,
    deterministic: bool = True,
    as_numpy: bool = True,
    batch_size: int = 256,
) -> dict[str, Any]:
    """Teacher outputs for a batch (the distillation targets of SPEC §7).

    ``bev``: (N, 15, H, W) uint8 (0–255) or (15, H, W) for one frame; ``state``: (N, 6) or (6,).
    Returns ``action`` (N, 2) (acc, steer) — the Beta mode when ``deterministic`` —, ``value`` (N,),
    ``alpha`` / ``beta`` (N, 2), ``feature`` (N, 256), ``maps``: a list of the 6 conv maps (N, C, h, w)
    (post-ReLU), and ``log_prob`` / ``entropy`` (N,). NumPy arrays unless ``as_numpy=False``.
    """
    pol = _policy_of(model_or_policy)
    was_training = pol.training
    pol.set_training_mode(False)
    bev_t = th.as_tensor(np.asarray(bev) if not isinstance(bev, th.Tensor) else bev)
    st_t = th.as_tensor(np.asarray(state, np.float32) if not isinstance(state, th.Tensor) else state).float()
    single = bev_t.ndim == 3
    if single:
        bev_t, st_t = bev_t[None], st_t[None]
    if bev_t.ndim != 4 or st_t.ndim != 2 or len(bev_t) != len(st_t):
        raise ValueError(f"export_features: need bev (N, C, H, W) and state (N, 6), got {tuple(bev_t.shape)} and {tuple(st_t.shape)}")
    expect = pol.observation_space["bev"].shape
    if tuple(bev_t.shape[1:]) != tuple(expect):
        raise ValueError(f"export_features: bev frames must be {expect}, got {tuple(bev_t.shape[1:])}")
    dev = pol.device
    chunks: list[dict[str, Any]] = []
    for i in range(0, len(bev_t), batch_size):
        b = to_conv_layout(bev_t[i : i + batch_size].to(dev)).float() / 255.0
        s = st_t[i : i + batch_size].to(dev)
        chunks.append(pol.forward_all(b, s, deterministic=deterministic))
    pol.set_training_mode(was_training)
    out: dict[str, Any] = {}
    for k in chunks[0]:
        if k == "maps":
            out[k] = [th.cat([c[k][j] for c in chunks]).contiguous() for j in range(len(chunks[0][k]))]
        else:
            out[k] = th.cat([c[k] for c in chunks])
    if as_numpy:
        out = {k: ([m.cpu().numpy() for m in v] if k == "maps" else v.cpu().numpy()) for k, v in out.items()}
    if single:
        out = {k: ([m[0] for m in v] if k == "maps" else v[0]) for k, v in out.items()}
    return out
