# @package _global_
# An Optuna search (hydra-optuna-sweeper, TPE) over the DQN's learning rate, target update interval and
# epsilon schedule, maximising the final evaluation success rate that train_dqn's main returns:
#   python -m abn_torchrl.train_dqn -m +sweep=optuna_dqn preset=quick
# Trials run n_jobs at a time on the chosen launcher (hydra/launcher=joblib locally, =slurm on a cluster).
defaults:
  - override /hydra/sweeper: optuna
  - override /hydra/sweeper/sampler: tpe

train:
  eval_episodes: 20          # the objective; fewer episodes make a noisier search

hydra:
  sweep:
    subdir: ${hydra.job.num}  # one folder per trial; its .hydra/overrides.yaml holds the sampled values
  sweeper:
    direction: maximize
    study_name: dqn
    n_trials: 16
    n_jobs: 2                # trials per batch handed to the launcher
    sampler:
      seed: 0
    params:
      train.lr: tag(log, interval(1e-4, 1e-3))
      train.target_update_interval: choice(100, 250, 500, 1000)
      train.eps_frames: range(20000, 120000, step=20000)  # 20k, 40k, ..., 100k
      train.eps_end: interval(0.02, 0.2)
