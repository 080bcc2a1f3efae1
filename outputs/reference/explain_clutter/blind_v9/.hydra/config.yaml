seeds:
  train: 0
  periodic_eval: 1000000
  navigation: 2000000
  distill: 3000000
  segnet_train: 4000000
  segnet_val: 4100000
  explain: 5000000
explain:
  states: 1000
  max_states_per_episode: 40
  collected_frames: 4000
  epsilon: 0.05
  methods:
  - attention
  - attention_action
  - visual_backprop
  - grad_cam
  - smoothgrad
  - integrated_gradients
  - perturbation
  - edges
  - random
  step: 128
  temperature: 1.0
  bootstrap: 2000
  examples: 6
  smoothgrad_samples: 16
  smoothgrad_noise: 0.15
  ig_steps: 32
  perturbation_sigma: 5.0
  perturbation_blur_sigma: 3.0
  perturbation_stride: 4
  sanity:
    states: 200
    frames: 5000
    epochs: 30
    milestones:
    - 15
    - 22
  ground_truth:
    states: 500
    max_distance_m: 1.5
    min_pixels: 8
    max_per_episode: 20
    max_episodes: 300
    dilation: 2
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
seed: ${seeds.explain}
torch_threads: 1
runs:
  v9_blind:
    dqn: /work/runs/v9_blind/checkpoints/dqn.pt
    branch: /work/runs/distill_v9/checkpoints/attention_branch.pt
