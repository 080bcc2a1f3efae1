# @package _global_
# The full budget: the agents committed in checkpoints/ were trained with this preset. Only what
# differs from the defaults (conf/train/dqn.yaml, conf/distill/default.yaml, evaluate.trials = 50).
train:
  frames: 250000
  lr: 2.5e-4                 # 5e-4 learnt as fast but its greedy success swung between 0.5 and 1.0 after 200k frames
  eval_episodes: 20          # also picks best.pt, so more episodes than the quick preset
