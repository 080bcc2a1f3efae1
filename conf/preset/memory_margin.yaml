# @package _global_
# The recipe of the best clutter navigators (docs/dqn.md: v48, v52; `dqn_semantic_memory_margin.pt` under
# outputs/reference/probes_clutter/v48_collision_margin/): the clutter preset plus a remembered range scan of what
# the camera has seen (24 bearing bins), how long the robot has stayed in one place, a wider sub-goal map and, in
# training only, a crash 8 cm before contact. 638 528 frames took 61-63 minutes for semantic on 2 CPUs (vm; rgb,
# v57, 120 minutes with work beside it on a host short of CPU), hence the longer time limit.
defaults:
  - clutter
  - _self_

env:
  obstacle_memory: 24
  stall_meter: 32
  collision_margin: 0.08
model:
  subgoal_channels: 16
train:
  max_minutes: 150
