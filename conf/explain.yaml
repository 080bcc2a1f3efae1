# python -m abn_torchrl.explain [runs=semantic] [preset=quick|paper|clutter]: how faithful each saliency
# method is to the frozen DQN's decisions (deletion / insertion, intervals, sanity check).
defaults:
  - seeds: default           # every stage's episode seeds (conf/seeds)
  - explain: default
  - distill: default         # the sanity check retrains a branch with distill's optimiser settings
  - maps: default            # read only by distill's config check, which also covers the distill group
  - runs: semantic_seeds     # conf/runs/: the (dqn, branch) checkpoint pairs, by name (3 semantic DQN seeds)
  - _self_
  - preset: null

seed: ${seeds.explain}       # held-out episodes: disjoint from training, evaluation, distillation and SegNet seeds
torch_threads: 1

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_explain
  job:
    name: explain          # the app is explain/__main__.py: its log is explain.log, not __main__.log
    chdir: false
