# python -m abn_torchrl.pipeline: every stage in order, results in one run folder.
defaults:
  - seeds: default           # every stage's episode seeds (conf/seeds)
  - env: default
  - model: qnet
  - train: dqn
  - distill: default
  - maps: default
  - explain: default
  - real_proxy: default      # the held-out real look (conf/real_proxy)
  - homes: default           # Table I's seen homes (conf/homes)
  - segnet: quick            # the SegNet trained when real_proxy.segnet is null
  - _self_
  - preset: quick            # quick (make run, <= 15 min) | paper (full budget) | clutter (the clutter agents' recipe)

seed: ${seeds.train}         # training episode seeds (see train_dqn.yaml)
eval_seed: ${seeds.periodic_eval}  # the training run's periodic evaluation episodes
resume: null
dqn_checkpoint: null         # evaluate this checkpoint (e.g. checkpoints/dqn_semantic.pt) instead of training
distill_seed: ${seeds.distill}  # attention-branch dataset episodes
explain_seed: ${seeds.explain}  # held-out episodes of the explanation-quality stage
evaluate:
  trials: 50                 # per column (sim and real proxy)
  real_trials_in_table: 10   # Table I's Real column: the first 10 real-proxy trials (the paper's 10 real runs)
  seed: ${seeds.navigation}   # held-out navigation trials
  trajectory_plots_per_layout: 2
  baselines: [follower, oracle]  # scripted rows in the seen and real columns (see evaluate.yaml)
  reliance: {max_distance_m: 1.5, min_pixels: 8}  # camera reliance on the seen trials (see evaluate.yaml)
real_proxy:
  segnet: null               # train a quick SegNet in the run; checkpoints/segnet.pt uses the committed one
tour:
  layouts: ${homes.seen}     # the seen homes
  seeds: [0, 1]              # one follower episode per layout and seed
  image_size: 96             # ego views rendered for the figures
  frames_in_strip: 6

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}
  sweep:
    dir: outputs/multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}
  job:
    chdir: false
