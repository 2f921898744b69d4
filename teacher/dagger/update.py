"""The DAgger updates: Adam on Beta NLL of the expert's label plus value MSE on detached features.

The value head is trained on *detached* features so the return scale cannot disturb the cloned
features. Labels are clipped ``bc.label_clip`` inside the unit interval (the Beta density is
unbounded at its edges). The network runs under bf16 autocast where ``bc.autocast_bf16`` says so;
the loss and the Beta head stay float32.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import torch as th

from teacher.config import BCConfig
from teacher.dagger.store import FrameStore

__all__ = ["NATIVE_BF16_PROBES", "cpu_has_native_bf16", "use_bf16", "optimizer_of", "bc_update", "run_updates"]

#: torch.cpu probes of native bf16 arithmetic (AVX-512 BF16, AMX tiles)
NATIVE_BF16_PROBES = ("_is_avx512_bf16_supported", "_is_amx_tile_supported")


def cpu_has_native_bf16() -> bool:
    """True where the CPU computes bf16 natively (AVX-512 BF16 or AMX tiles), as torch's CPU probes say.

    The probes are private torch helpers; a torch without them counts as no native bf16 (float32 is
    never the slow choice)."""
    return any(bool(getattr(th.cpu, name, lambda: False)()) for name in NATIVE_BF16_PROBES)


def use_bf16(cfg: BCConfig) -> bool:
    """Whether the updates run under bf16 autocast (``"auto"``: the CPU has native bf16 arithmetic)."""
    if cfg.autocast_bf16 == "auto":
        return cpu_has_native_bf16()
    return bool(cfg.autocast_bf16)


def optimizer_of(policy, cfg: BCConfig) -> th.optim.Optimizer:
    """The DAgger updates' Adam (a resumed run starts a fresh one)."""
    return th.optim.Adam(policy.parameters(), lr=cfg.lr)


def bc_update(policy, optimizer, bev: np.ndarray, state: np.ndarray, label: np.ndarray, ret: np.ndarray,
              cfg: BCConfig, bf16: bool = False) -> dict[str, float]:
    """One Adam step of Beta NLL (+ value MSE on detached features)."""
    policy.set_training_mode(True)
    obs = {"bev": th.as_tensor(bev), "state": th.as_tensor(state)}
    with th.autocast("cpu", dtype=th.bfloat16, enabled=bf16):
        features = policy.extract_features(obs)
        latent_pi = policy.mlp_extractor.forward_actor(features)
        latent_vf = policy.mlp_extractor.forward_critic(features.detach())
    latent_pi, latent_vf = latent_pi.float(), latent_vf.float()
    dist = policy._get_action_dist_from_latent(latent_pi)
    c = float(cfg.label_clip)
    target = th.as_tensor(np.clip(label, -1.0 + 2 * c, 1.0 - 2 * c), dtype=th.float32)
    nll = -dist.log_prob(target).mean()
    value = policy.value_net(latent_vf).squeeze(-1)
    vf = th.nn.functional.mse_loss(value, th.as_tensor(ret))
    loss = nll + cfg.vf_coef * vf
    optimizer.zero_grad()
    loss.backward()
    th.nn.utils.clip_grad_norm_(policy.parameters(), cfg.max_grad_norm)
    optimizer.step()
    with th.no_grad():
        mode = dist.mode()
        l1 = (mode - th.as_tensor(label)).abs().mean(0)
    return {"nll": float(nll.detach()), "vf_mse": float(vf.detach()), "l1_acc": float(l1[0]), "l1_steer": float(l1[1])}


def run_updates(policy, optimizer, store: FrameStore, cfg: BCConfig, rng: np.random.Generator, n_up: int, *,
                log: Callable[[str], None], tag: str, lr_of: Callable[[int], float] | None = None) -> dict[str, list[float]]:
    """``n_up`` weighted-minibatch updates on ``store`` (``lr_of(u)``: the rate of update ``u``; None: as set)."""
    agg: dict[str, list[float]] = {}
    draw = store.sampler(rng)
    bf16 = use_bf16(cfg)
    threads = th.get_num_threads()
    if cfg.torch_threads:
        th.set_num_threads(int(cfg.torch_threads))
    for u in range(n_up):
        if lr_of is not None:
            for group in optimizer.param_groups:
                group["lr"] = lr_of(u)
        bev, f = store.batch(draw(cfg.batch_size))
        m = bc_update(policy, optimizer, bev, f["states"], f["labels"], f["returns"], cfg, bf16)
        for key, v in m.items():
            agg.setdefault(key, []).append(v)
        if (u + 1) % 100 == 0:
            log(f"[bc] {tag} update {u + 1}/{n_up} " + " ".join(f"{a}={np.mean(b[-100:]):.3f}" for a, b in agg.items()))
    th.set_num_threads(threads)
    policy.set_training_mode(False)
    return agg
