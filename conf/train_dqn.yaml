# python -m abn_torchrl.train_dqn: DQN training with torchrl collectors, checkpoints and resume.
defaults:
  - seeds: default           # every stage's episode seeds (conf/seeds)
  - env: default
  - model: qnet
  - train: dqn
  - _self_
  - preset: null             # preset=quick | paper | clutter (conf/preset/)

seed: ${seeds.train}         # training episodes use env seeds seed, seed+1, ... (one per worker)
eval_seed: ${seeds.periodic_eval}  # held-out evaluation episodes use eval_seed + i
resume: null                 # path of a checkpoint or run folder to continue

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_train_dqn
  sweep:
    dir: outputs/multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}_train_dqn
    subdir: ${hydra.job.override_dirname}
  job:
    chdir: false
    config:
      override_dirname:
        exclude_keys: [resume, train.collector]  # how a run collects, not what it learns: not in the folder name
