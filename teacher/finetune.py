"""PPO that fine-tunes a cloned policy: :class:`FinetunePPO`, stable-baselines3's ``PPO`` with a critic
warm-up and an annealed KL term toward the clone.

The teacher's PPO starts from a behaviour-cloned policy (:mod:`teacher.dagger`). Two mechanisms keep
PPO's first updates from undoing the cloning. Each is a key of :class:`~teacher.config.PPOConfig`, and
with both off :func:`teacher.ppo.build_model` builds plain SB3 ``PPO``:

* **Critic warm-up** (``critic_warmup_max_steps`` > 0, ``critic_warmup_ev``). A cloned actor comes
  with a critic that has never been fitted to the actor's returns. Its advantages are noise, and PPO's
  first policy steps follow that noise away from the clone. Nair et al. 2020 (AWAC, "Accelerating
  online reinforcement learning with offline datasets") describe this collapse when actor-critic
  fine-tuning starts from a behaviour-cloned policy. The fix is to fit the critic first. Until the
  explained variance of a rollout (SB3's ``explained_variance(values, returns)``, the critic that
  collected the rollout against its GAE returns) reaches ``critic_warmup_ev``, each update trains the
  value function only, on rollouts of the frozen clone. The budget is at most
  ``critic_warmup_max_steps`` env steps of such rollouts. These are ordinary env steps and count in
  ``num_timesteps``. Each update logs ``train/critic_warmup`` (1 during the warm-up, 0 after).

  **What the warm-up trains.** RoachPolicy's value head shares the feature extractor with the actor
  (SB3's ``share_features_extractor``: the convs, the state MLP and the fusion MLP that make the
  256-d feature). Behind it the actor and the critic have separate MLPs (``net_arch`` pi / vf) and
  separate output layers. The warm-up trains the **value head only**: ``mlp_extractor.value_net``
  and ``value_net``, plus ``vf_features_extractor`` when a policy does not share its extractor
  (:func:`critic_parameters`). The features are computed without gradients, so the actor's outputs
  are bit-identical after the warm-up. The loss is PPO's value term, ``vf_coef`` times the MSE to the
  returns, clipped by ``clip_range_vf`` when that is set. The policy loss and the entropy bonus are
  not applied. The updates use PPO's optimizer, learning rate, epochs, minibatches and grad-norm
  clip. The actor's parameters get no gradient (``None``), so Adam leaves them and their moments
  untouched; the critic's moments carry over into PPO.

  A rollout whose explained variance reaches the threshold, or that would take the warm-up past
  ``critic_warmup_max_steps``, is used for a full PPO update; the warm-up ends at that rollout's first
  env step (``critic_warmup_end``). So the warm-up never exceeds ``critic_warmup_max_steps``, and the
  config asks for at least one rollout (``n_steps x n_envs``) when it is on.

* **KL toward the clone, annealed** (``clone_kl_coef`` > 0, ``clone_kl_anneal_steps``). From the end of
  the warm-up, PPO's loss gets the term ``coef(t) * mean_batch KL(pi_clone(.|s) || pi(.|s))``, where
  the KL sums over the independent Beta distributions of both action dimensions. The coefficient
  falls linearly to 0::

      coef(t) = clone_kl_coef * max(0, 1 - (t - critic_warmup_end) / clone_kl_anneal_steps)

  Here ``t`` is the env step at which the update's rollout began (``num_timesteps`` minus one
  rollout), so the first policy update gets the full coefficient. The term is the annealed pull
  toward a prior policy of DAPG (Rajeswaran et al. 2018, "Learning complex dexterous manipulation
  with deep reinforcement learning and demonstrations": a behaviour-cloning term whose weight decays
  during policy-gradient fine-tuning), written as a KL to the clone's distribution. It serves the aim
  of Jump-Start RL (Uchendu et al. 2023, "Jump-start reinforcement learning"): a guide policy's
  influence handed over to the learner over the course of training. The clone
  (``clone_policy``) is a frozen copy of the policy when fine-tuning starts, i.e. at the first
  ``learn()``, or any ``learn(reset_num_timesteps=True)``: the checkpoint the run warm-started from.
  Each update logs ``train/clone_kl`` (the mean over its minibatches) and ``train/clone_kl_coef``.
  Once the coefficient is 0 the update is SB3's own ``PPO.train`` and only ``train/clone_kl_coef``
  (0) is logged.

**Saving and resuming.** The clone's weights are one more state dict of the zip
(``_get_torch_save_params``). ``finetune_start`` (the env step at which fine-tuning began) and
``critic_warmup_end`` are plain attributes and are saved with SB3's data. The schedule is a function
of ``num_timesteps`` and those two attributes only, so a loaded model
(:func:`teacher.checkpoint.load_model` picks this class for such a zip) continues with the same clone
at the same point of the warm-up and the anneal.

**Why** :meth:`FinetunePPO._train_with_clone_kl` **copies SB3's loop.** SB3's ``PPO.train`` builds
its loss inline, and SB3 2.x has no hook for another loss term. Without a copy, the KL term would
have to come in by patching the policy's ``evaluate_actions`` and its optimizer's ``zero_grad``
during training, which depends on the call order inside ``PPO.train`` just as much and is harder to
read. The copy is SB3 2.x's ``PPO.train`` line for line. It adds only the clone's forward pass, the
``coef * kl`` term of the loss and the ``train/clone_kl*`` logs. A test checks that, with the term at
0, it updates bit for bit as ``PPO.train`` does. The copy runs only while the term is on; the warm-up
has its own value-only loop, and after the anneal ``PPO.train`` itself runs.
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3 import PPO
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.utils import explained_variance
from torch.nn import functional as F

__all__ = ["FinetunePPO", "FINETUNE_MARKER", "critic_parameters", "actor_parameters", "distribution_kl", "clone_kl"]

#: an attribute of every FinetunePPO, hence a key of its zip's ``data`` (how a loader tells the class)
FINETUNE_MARKER = "finetune_start"


def critic_parameters(policy: ActorCriticPolicy) -> list[th.nn.Parameter]:
    """The parameters the critic warm-up trains: the value MLP and the value layer, plus the critic's
    own feature extractor when the policy does not share one with the actor."""
    mods = [policy.mlp_extractor.value_net, policy.value_net]
    if not policy.share_features_extractor:
        mods.append(policy.vf_features_extractor)
    return [p for m in mods for p in m.parameters()]


def actor_parameters(policy: ActorCriticPolicy) -> list[th.nn.Parameter]:
    """Every parameter of ``policy`` that :func:`critic_parameters` leaves out (the actor and the shared
    feature extractor): the ones the warm-up never changes."""
    critic = {id(p) for p in critic_parameters(policy)}
    return [p for p in policy.parameters() if id(p) not in critic]


def distribution_kl(p, q) -> th.Tensor:
    """KL(p || q) per sample of two SB3 distributions of the same kind (Beta for RoachPolicy), summed
    over the independent action dimensions."""
    kl = th.distributions.kl_divergence(p.distribution, q.distribution)
    return kl.sum(dim=-1) if kl.dim() > 1 else kl


def clone_kl(policy: ActorCriticPolicy, clone: ActorCriticPolicy, obs) -> th.Tensor:
    """KL(clone(.|s) || policy(.|s)) per sample of the observations ``obs`` (tensors); the clone's side
    without gradients."""
    with th.no_grad():
        p = clone.get_distribution(obs)
    return distribution_kl(p, policy.get_distribution(obs))


class FinetunePPO(PPO):
    """SB3 ``PPO`` with a critic warm-up and an annealed KL toward the clone (see the module docstring).

    Extra keywords (:class:`~teacher.config.PPOConfig`'s names): ``critic_warmup_ev`` (in (0, 1]),
    ``critic_warmup_max_steps`` (env steps, 0: no warm-up), ``clone_kl_coef`` (>= 0, 0: no KL term),
    ``clone_kl_anneal_steps`` (env steps, >= 1). Everything else is ``PPO``'s.
    """

    def __init__(self, policy, env, *, critic_warmup_ev: float = 0.5, critic_warmup_max_steps: int = 0,
                 clone_kl_coef: float = 0.0, clone_kl_anneal_steps: int = 1_000_000, **kwargs: Any) -> None:
        if not 0.0 < float(critic_warmup_ev) <= 1.0:
            raise ValueError(f"critic_warmup_ev: need 0 < ev <= 1, got {critic_warmup_ev}")
        if int(critic_warmup_max_steps) < 0:
            raise ValueError(f"critic_warmup_max_steps: need >= 0, got {critic_warmup_max_steps}")
        if not float(clone_kl_coef) >= 0.0:
            raise ValueError(f"clone_kl_coef: need >= 0, got {clone_kl_coef}")
        if int(clone_kl_anneal_steps) < 1:
            raise ValueError(f"clone_kl_anneal_steps: need >= 1, got {clone_kl_anneal_steps}")
        self.critic_warmup_ev = float(critic_warmup_ev)
        self.critic_warmup_max_steps = int(critic_warmup_max_steps)
        self.clone_kl_coef = float(clone_kl_coef)
        self.clone_kl_anneal_steps = int(clone_kl_anneal_steps)
        #: env step at which fine-tuning began (None: not yet), and the one at which the warm-up ended
        self.finetune_start: int | None = None
        self.critic_warmup_end: int | None = None
        self.clone_policy: ActorCriticPolicy | None = None
        super().__init__(policy, env, **kwargs)

    # --- setup, saving ------------------------------------------------------------------------
    def _setup_model(self) -> None:
        super()._setup_model()
        self.clone_policy = None
        if self.clone_kl_coef > 0:
            # a structural copy that receives its weights at the start of fine-tuning (or from a zip);
            # deepcopy draws no random numbers, so the run's RNG streams stay those of plain PPO
            self.clone_policy = copy.deepcopy(self.policy)
            self.clone_policy.set_training_mode(False)
            self.clone_policy.requires_grad_(False)

    def _get_torch_save_params(self) -> tuple[list[str], list[str]]:
        state_dicts, variables = super()._get_torch_save_params()
        if self.clone_policy is not None:
            state_dicts = [*state_dicts, "clone_policy"]
        return state_dicts, variables

    def _setup_learn(self, total_timesteps: int, callback=None, reset_num_timesteps: bool = True,
                     tb_log_name: str = "run", progress_bar: bool = False):
        out = super()._setup_learn(total_timesteps, callback, reset_num_timesteps, tb_log_name, progress_bar)
        if reset_num_timesteps or self.finetune_start is None:
            self.start_finetuning()
        return out

    def start_finetuning(self) -> None:
        """Fine-tuning starts here: the clone := the current policy, the warm-up starts at ``num_timesteps``.
        (``learn()`` calls it on a fresh model and on ``reset_num_timesteps=True``.)"""
        self.finetune_start = int(self.num_timesteps)
        self.critic_warmup_end = None
        if self.clone_policy is not None:
            self.clone_policy.load_state_dict(self.policy.state_dict())

    # --- the schedule ---------------------------------------------------------------------------
    @property
    def rollout_steps(self) -> int:
        """Env steps per rollout (``n_steps x n_envs``)."""
        return int(self.n_steps * self.n_envs)

    @property
    def in_critic_warmup(self) -> bool:
        """Has the warm-up not ended yet?"""
        return self.critic_warmup_end is None

    def clone_kl_coef_at(self, step: int) -> float:
        """The KL coefficient of an update whose rollout began at env step ``step`` (0 during the warm-up)."""
        if self.clone_kl_coef <= 0 or self.critic_warmup_end is None:
            return 0.0
        frac = (int(step) - self.critic_warmup_end) / self.clone_kl_anneal_steps
        return self.clone_kl_coef * min(max(1.0 - frac, 0.0), 1.0)

    def _warmup_continues(self, ev: float) -> bool:
        """Is the rollout just collected one for a value-only update? (EV below the threshold, and the
        warm-up's env steps with this rollout within ``critic_warmup_max_steps``.)"""
        assert self.finetune_start is not None
        within = self.num_timesteps - self.finetune_start <= self.critic_warmup_max_steps
        return within and not (ev >= self.critic_warmup_ev)  # NaN (constant returns) keeps warming up

    # --- updates --------------------------------------------------------------------------------
    def train(self) -> None:
        rollout_start = int(self.num_timesteps - self.rollout_steps)
        if self.in_critic_warmup:
            ev = explained_variance(self.rollout_buffer.values.flatten(), self.rollout_buffer.returns.flatten())
            if self._warmup_continues(ev):
                self._train_critic(ev)
                self.logger.record("train/critic_warmup", 1)
                return
            self.critic_warmup_end = rollout_start
        self.logger.record("train/critic_warmup", 0)
        coef = self.clone_kl_coef_at(rollout_start)
        if coef > 0:
            self._train_with_clone_kl(coef)
        else:
            super().train()
            if self.clone_kl_coef > 0:
                self.logger.record("train/clone_kl_coef", 0.0)

    def _critic_values(self, obs) -> th.Tensor:
        """The value of ``obs`` with gradients into :func:`critic_parameters` only."""
        pol = self.policy
        if pol.share_features_extractor:
            with th.no_grad():  # the shared extractor is the actor's too: frozen
                features = pol.extract_features(obs, pol.features_extractor)
        else:
            features = pol.extract_features(obs, pol.vf_features_extractor)
        return pol.value_net(pol.mlp_extractor.forward_critic(features))

    def _train_critic(self, explained_var: float) -> None:
        """One warm-up update: PPO's value loss on the rollout buffer, into the value head only
        (``explained_var``: the rollout's, logged)."""
        self.policy.set_training_mode(True)
        self._update_learning_rate(self.policy.optimizer)
        clip_range_vf = None
        if self.clip_range_vf is not None:
            clip_range_vf = self.clip_range_vf(self._current_progress_remaining)  # type: ignore[operator]
        params = critic_parameters(self.policy)
        value_losses = []
        for _epoch in range(self.n_epochs):
            for rollout_data in self.rollout_buffer.get(self.batch_size):
                values = self._critic_values(rollout_data.observations).flatten()
                if clip_range_vf is None:
                    values_pred = values
                else:
                    values_pred = rollout_data.old_values + th.clamp(values - rollout_data.old_values,
                                                                     -clip_range_vf, clip_range_vf)
                value_loss = F.mse_loss(rollout_data.returns, values_pred)
                value_losses.append(value_loss.item())
                # every grad None first: Adam skips a parameter without a gradient, state and all
                self.policy.optimizer.zero_grad(set_to_none=True)
                (self.vf_coef * value_loss).backward()
                th.nn.utils.clip_grad_norm_(params, self.max_grad_norm)
                self.policy.optimizer.step()
            self._n_updates += 1
        self.logger.record("train/value_loss", np.mean(value_losses))
        self.logger.record("train/explained_variance", explained_var)
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        if clip_range_vf is not None:
            self.logger.record("train/clip_range_vf", clip_range_vf)

    def _train_with_clone_kl(self, clone_kl_coef: float) -> None:
        """SB3 2.x ``PPO.train`` with ``clone_kl_coef * KL(clone || policy)`` added to the loss (marked
        ``# clone KL``; everything else is SB3's, see the module docstring)."""
        assert self.clone_policy is not None
        # Switch to train mode (this affects batch norm / dropout)
        self.policy.set_training_mode(True)
        # Update optimizer learning rate
        self._update_learning_rate(self.policy.optimizer)
        # Compute current clip range
        clip_range = self.clip_range(self._current_progress_remaining)  # type: ignore[operator]
        # Optional: clip range for the value function
        if self.clip_range_vf is not None:
            clip_range_vf = self.clip_range_vf(self._current_progress_remaining)  # type: ignore[operator]

        entropy_losses = []
        pg_losses, value_losses = [], []
        clip_fractions = []
        clone_kls = []  # clone KL

        continue_training = True
        # train for n_epochs epochs
        for epoch in range(self.n_epochs):
            approx_kl_divs = []
            # Do a complete pass on the rollout buffer
            for rollout_data in self.rollout_buffer.get(self.batch_size):
                actions = rollout_data.actions
                if isinstance(self.action_space, spaces.Discrete):
                    # Convert discrete action from float to long
                    actions = rollout_data.actions.long().flatten()

                values, log_prob, entropy = self.policy.evaluate_actions(rollout_data.observations, actions)
                # clone KL: evaluate_actions leaves this minibatch's distribution in policy.action_dist
                # (SB3 distributions are set in place); the clone's side is a forward without gradients
                dist = self.policy.action_dist
                with th.no_grad():
                    clone_dist = self.clone_policy.get_distribution(rollout_data.observations)
                clone_kl_term = distribution_kl(clone_dist, dist).mean()
                clone_kls.append(clone_kl_term.item())
                values = values.flatten()
                # Normalize advantage
                advantages = rollout_data.advantages
                # Normalization does not make sense if mini batchsize == 1, see GH issue #325
                if self.normalize_advantage and len(advantages) > 1:
                    advantages = (advantages - advantages.mean()) / (advantages.std() + 1e-8)

                # ratio between old and new policy, should be one at the first iteration
                ratio = th.exp(log_prob - rollout_data.old_log_prob)

                # clipped surrogate loss
                policy_loss_1 = advantages * ratio
                policy_loss_2 = advantages * th.clamp(ratio, 1 - clip_range, 1 + clip_range)
                policy_loss = -th.min(policy_loss_1, policy_loss_2).mean()

                # Logging
                pg_losses.append(policy_loss.item())
                clip_fraction = th.mean((th.abs(ratio - 1) > clip_range).float()).item()
                clip_fractions.append(clip_fraction)

                if self.clip_range_vf is None:
                    # No clipping
                    values_pred = values
                else:
                    # Clip the difference between old and new value
                    # NOTE: this depends on the reward scaling
                    values_pred = rollout_data.old_values + th.clamp(
                        values - rollout_data.old_values, -clip_range_vf, clip_range_vf
                    )
                # Value loss using the TD(gae_lambda) target
                value_loss = F.mse_loss(rollout_data.returns, values_pred)
                value_losses.append(value_loss.item())

                # Entropy loss favor exploration
                if entropy is None:
                    # Approximate entropy when no analytical form
                    entropy_loss = -th.mean(-log_prob)
                else:
                    entropy_loss = -th.mean(entropy)

                entropy_losses.append(entropy_loss.item())

                loss = policy_loss + self.ent_coef * entropy_loss + self.vf_coef * value_loss
                loss = loss + clone_kl_coef * clone_kl_term  # clone KL

                # Calculate approximate form of reverse KL Divergence for early stopping
                # see issue #417: https://github.com/DLR-RM/stable-baselines3/issues/417
                # and discussion in PR #419: https://github.com/DLR-RM/stable-baselines3/pull/419
                # and Schulman blog: http://joschu.net/blog/kl-approx.html
                with th.no_grad():
                    log_ratio = log_prob - rollout_data.old_log_prob
                    approx_kl_div = th.mean((th.exp(log_ratio) - 1) - log_ratio).cpu().numpy()
                    approx_kl_divs.append(approx_kl_div)

                if self.target_kl is not None and approx_kl_div > 1.5 * self.target_kl:
                    continue_training = False
                    if self.verbose >= 1:
                        print(f"Early stopping at step {epoch} due to reaching max kl: {approx_kl_div:.2f}")
                    break

                # Optimization step
                self.policy.optimizer.zero_grad()
                loss.backward()
                # Clip grad norm
                th.nn.utils.clip_grad_norm_(self.policy.parameters(), self.max_grad_norm)
                self.policy.optimizer.step()

            self._n_updates += 1
            if not continue_training:
                break

        explained_var = explained_variance(self.rollout_buffer.values.flatten(), self.rollout_buffer.returns.flatten())

        # Logs
        self.logger.record("train/entropy_loss", np.mean(entropy_losses))
        self.logger.record("train/policy_gradient_loss", np.mean(pg_losses))
        self.logger.record("train/value_loss", np.mean(value_losses))
        self.logger.record("train/approx_kl", np.mean(approx_kl_divs))
        self.logger.record("train/clip_fraction", np.mean(clip_fractions))
        self.logger.record("train/loss", loss.item())
        self.logger.record("train/explained_variance", explained_var)
        if hasattr(self.policy, "log_std"):
            self.logger.record("train/std", th.exp(self.policy.log_std).mean().item())

        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")
        self.logger.record("train/clip_range", clip_range)
        if self.clip_range_vf is not None:
            self.logger.record("train/clip_range_vf", clip_range_vf)
        self.logger.record("train/clone_kl", np.mean(clone_kls))  # clone KL
        self.logger.record("train/clone_kl_coef", clone_kl_coef)  # clone KL
