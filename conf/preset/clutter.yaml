# @package _global_
# The clutter task's training recipe (docs/dqn.md: v16, `outputs/reference/probes_clutter/v16_crash15/`; the committed
# agents add preset=memory_margin over it): the paper preset's learning rate and evaluation, plus memory of the last 4
# actions, a 120-degree camera, shaped rewards (a step cost, geodesic progress, a harder crash), 3-step returns, a
# larger replay and the final selection of best.pt among the top 3 periodic evaluations. 638 528 frames take about 60
# minutes on 2 CPUs.
defaults:
  - paper
  - _self_

env:
  previous_action: 4
  camera_fov_deg: 120
  rewards:
    step: -0.05
    progress: geodesic
    crash: -15
train:
  frames: 638528
  max_minutes: 60
  n_steps: 3
  buffer_size: 50000
  eps_frames: 200000
  eps_end: 0.05
  select_top_k: 3
  select_episodes: 50
