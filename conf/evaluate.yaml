# python -m abn_torchrl.evaluate checkpoint=PATH [trials=50] [seed=S] [env.appearance=real]
# The env is the checkpoint's own env config; any env.* override on the command line replaces that key.
defaults:
  - env: default
  - _self_

checkpoint: ???              # a dqn checkpoint (or its run folder), or a list of them for one table
trials: 50                   # the paper's 50 simulated trials
seed: 2000000                # held-out episode seeds seed, seed+1, ...: disjoint from training and from
                             # the training runs' periodic evaluation (eval_seed = 1000000)
trajectory_plots_per_layout: 2
torch_threads: 1

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_evaluate
  job:
    chdir: false
