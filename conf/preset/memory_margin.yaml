# @package _global_
# The recipe of the committed agents (docs/dqn.md "Committed agents": semantic v48, v52, v60, rgb v57, depth v59,
# blind v58): the clutter preset plus a remembered range scan of what the camera has seen (24 bearing bins), how long
# the robot has stayed in one place, a wider sub-goal map and, in training only, a crash 8 cm before contact. 638 528
# frames took 61-63 minutes for semantic on 2 CPUs (vm; rgb, v57, 120 minutes with work beside it on a host short of
# CPU), hence the longer time limit.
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
