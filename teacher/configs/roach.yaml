# The teacher recipe's values, listed for reading: they are the defaults of teacher.config.TeacherConfig
# (a test checks that this file equals them). The why of each departure from Roach is in teacher/config.py.
#   thinktwice teacher train --config teacher/configs/roach.yaml --out runs/roach [--set bc.iterations=3]
ppo:
  n_envs: 2
  n_timesteps: 0                 # no PPO: fine-tuning the clone lowered its driving score
  learning_rate: 2.0e-5
  n_steps: 1024
  batch_size: 256
  n_epochs: 4
  gamma: 0.99
  gae_lambda: 0.9
  clip_range: 0.2
  clip_range_vf: null
  normalize_advantage: false
  ent_coef: 0.01
  vf_coef: 0.5
  max_grad_norm: 0.5
  target_kl: 0.01
  stats_window_size: 100
  critic_warmup_ev: 0.5          # critic warm-up (teacher.finetune): value-only updates until this EV,
  critic_warmup_max_steps: 0     #   for at most this many env steps (0: no warm-up)
  clone_kl_coef: 0.0             # KL toward the clone at the warm-up's end (0: off),
  clone_kl_anneal_steps: 1000000 #   falling linearly to 0 over this many env steps

policy:
  cls: teacher.policy:RoachPolicy
  convs: null                    # teacher.policy.default_convs(bev.size_px)
  state_hidden: [256, 256]
  fc_hidden: [512, 256]
  net_arch: {pi: [256, 256], vf: [256, 256]}
  dist_init: [[1.0, 2.5], [1.0, 1.0]]
  min_concentration: 0.001
  state_mask: [0, 1, 0, 1, 1, 1]   # previous throttle / brake hidden (copycat)

bev:
  size_px: 96
  pixels_per_meter: 2.5
  ego_from_bottom_px: null
  route_thickness_px: null
  light_thickness_px: null
  pedestrian_min_side_m: 1.6     # Roach's code; at 2.5 px/m SPEC's 0.8 m is 2 px

env:
  towns: [town01, town03, town04, town06, town02]   # the training towns; never town05 (held out)
  town_weights: null
  density_range: [0.5, 1.5]
  route_length: [200.0, 1000.0]
  tick_hz: 10.0
  jaywalk_share: 0.05
  suite_share: 0.5
  suite_holdout: 2
  benchmarks_path: null

reward:
  max_speed: 6.0
  slow_zone_m: 5.0
  vehicle_stop_m: 8.0
  pedestrian_stop_m: 6.0
  light_stop_m: 5.0
  stop_sign_stop_m: 5.0
  corridor_m: 2.0
  pedestrian_corridor_m: 2.5
  pedestrian_lookahead_s: 1.0
  position_scale_m: 2.0
  steer_change: 0.01
  action_penalty: 0.1
  blocked_speed_ms: 0.1
  blocked_s: 90.0
  min_lateral_threshold_m: 3.5
  lateral_jump_m: 0.8
  lateral_margin_m: 0.5

bc:
  enabled: true
  iterations: 14
  steps_per_iter: 24000
  beta0: 1.0
  beta_decay: 0.5
  updates_per_iter: 800
  first_updates: 1200
  batch_size: 256
  lr: 3.0e-4
  lr_final: 5.0e-5
  max_grad_norm: 1.0
  vf_coef: 0.05
  label_clip: 0.02
  gamma: 0.99
  max_frames: 300000
  stationary_keep: 0.4
  blocked_s: 20.0
  expert: autopilot
  expert_config: {max_speed: 4.5, gap_min_m: 4.0, headway_s: 1.2, off_route_m: 1000.0}   # slower, wider gap
  policy_deterministic: true
  seed: 0
  brake_weight: 3.0
  failure_weight: 4.0
  failure_window_s: 3.0
  start_weight: 5.0
  turn_weight: 4.0
  turn_steer: 0.3
  label_median_ticks: 5
  anneal_updates: 1200
  anneal_lr_final: 1.0e-5
  torch_threads: 2
  autocast_bf16: auto

train:
  seed: 0
  vec_env: subproc
  torch_threads: 1
  checkpoint_freq: 10000
  keep_checkpoints: 5
  eval_freq: 30000
  eval_suite: teacher_val
  eval_benchmarks: teacher/configs/benchmarks_teacher.yaml
  eval_workers: 2
  eval_after_bc_iterations: true
  verbose: 1
  time_budget_s: 6900
