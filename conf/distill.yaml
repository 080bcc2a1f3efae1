# python -m abn_torchrl.distill dqn_checkpoint=PATH: train an attention branch on a frozen DQN.
defaults:
  - seeds: default           # every stage's episode seeds (conf/seeds)
  - distill: default
  - maps: default
  - _self_
  - preset: null             # preset=quick | paper | clutter

dqn_checkpoint: ???          # a dqn checkpoint (or its run folder), e.g. checkpoints/dqn_semantic.pt
seed: ${seeds.distill}       # seeds the single env whose episode stream gives the dataset (not seed + i per episode),
                             # the random actions, the train/validation split, and the branch's init and batch order;
                             # layout i's map GIF runs episode seed + 10000 + i. Apart from DQN training/evaluation seeds
torch_threads: 1

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_distill
  job:
    chdir: false
