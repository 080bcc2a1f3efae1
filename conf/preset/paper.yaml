# @package _global_
# The full budget: the agents committed in checkpoints/ were trained with this preset.
train:
  frames: 400000
  eps_frames: 100000
  eval_every_frames: 25000
  checkpoint_every_frames: 25000
  eval_episodes: 10
evaluate:
  trials: 50
distill:
  frames: 20000
  epochs: 100
  milestones: [50, 75]
