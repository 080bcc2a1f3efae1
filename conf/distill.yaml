# python -m abn_torchrl.distill dqn_checkpoint=PATH: train an attention branch on a frozen DQN.
defaults:
  - _self_
  - preset: null             # preset=quick | paper

dqn_checkpoint: ???          # a dqn checkpoint (or its run folder), e.g. checkpoints/dqn_semantic.pt
seed: 3000000                # dataset episodes use seeds seed, seed+1, ...: disjoint from DQN training and evaluation
distill:
  frames: 20000              # states collected by running the DQN
  epsilon: 0.05              # random actions while collecting, for coverage (labels stay the DQN's argmax)
  val_fraction: 0.1          # share of episodes held out for validation
  epochs: 100                # the paper's schedule: SGD + momentum, lr 0.1, /10 at epochs 50 and 75
  milestones: [50, 75]
  lr: 0.1
  momentum: 0.9
  weight_decay: 1.0e-4
  batch_size: 128
  hidden: [64, 64]           # 3x3 conv widths of the branch before its 1x1 conv to one channel per action
  map_variant: mean          # mean (the paper's) | action (the chosen action's channel)
maps:
  sweep_images: 8            # images in the sub-goal sweep figure
  sweep_distance_m: 1.0
  gif_max_steps: 80          # frames per rollout GIF (one GIF per layout)
torch_threads: 1

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_distill
  job:
    chdir: false
