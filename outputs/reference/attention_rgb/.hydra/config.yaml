distill:
  frames: 20000
  epsilon: 0.05
  val_fraction: 0.1
  epochs: 100
  milestones:
  - 50
  - 75
  lr: 0.1
  momentum: 0.9
  weight_decay: 0.0001
  batch_size: 128
  hidden:
  - 32
  map_variant: mean
maps:
  sweep_images: 8
  sweep_distance_m: 1.0
  gif_max_steps: 80
dqn_checkpoint: checkpoints/dqn_rgb.pt
seed: 3000000
torch_threads: 1
train:
  frames: 250000
  eps_frames: 100000
  lr: 0.00025
  eval_every_frames: 25000
  checkpoint_every_frames: 25000
  eval_episodes: 20
evaluate:
  trials: 50
