# @package _global_
# The full budget: the agents committed in checkpoints/ were trained with this preset.
train:
  frames: 250000
  eps_frames: 100000
  lr: 2.5e-4                 # 5e-4 learnt as fast but its greedy success swung between 0.5 and 1.0 after 200k frames
  eval_every_frames: 25000
  checkpoint_every_frames: 25000
  eval_episodes: 20          # also picks best.pt, so more episodes than the quick preset
evaluate:
  trials: 50
distill:
  frames: 20000
  epochs: 100
  milestones: [50, 75]
