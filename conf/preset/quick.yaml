# @package _global_
# The whole pipeline in <= 15 minutes on 2 CPUs (what `make run` uses): a short DQN training.
train:
  frames: 60000
  eps_frames: 30000
  eval_every_frames: 20000
  checkpoint_every_frames: 20000
  eval_episodes: 5
evaluate:
  trials: 20
tour:
  seeds: [0]
distill:
  frames: 5000
  epochs: 20
  milestones: [10, 15]
explain:
  states: 300
  collected_frames: 1500
  bootstrap: 1000
  smoothgrad_samples: 8
  ig_steps: 16
  ground_truth:
    states: 100
    max_episodes: 60
  sanity:
    states: 100
    frames: 1000
    epochs: 10
    milestones: [5, 8]
