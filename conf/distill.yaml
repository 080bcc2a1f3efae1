# python -m abn_torchrl.distill dqn_checkpoint=PATH: train an attention branch on a frozen DQN.
defaults:
  - distill: default
  - maps: default
  - _self_
  - preset: null             # preset=quick | paper

dqn_checkpoint: ???          # a dqn checkpoint (or its run folder), e.g. checkpoints/dqn_semantic.pt
seed: 3000000                # dataset episodes use seeds seed, seed+1, ...: disjoint from DQN training and evaluation
torch_threads: 1

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_distill
  job:
    chdir: false
