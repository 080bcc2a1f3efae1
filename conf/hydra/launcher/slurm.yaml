# Slurm through submitit (hydra-submitit-launcher): hydra/launcher=slurm is hydra-submitit-launcher's
# submitit_slurm (the defaults list below) with this project's defaults; override any key:
#   python -m abn_torchrl.train_dqn -m hydra/launcher=slurm hydra.launcher.partition=cpu env.input=rgb,depth,semantic
# (hydra/launcher=submitit_slurm also works, with the plugin's own defaults: no CPU count, a 60 min limit.)
# Every job runs `python -m abn_torchrl.train_dqn` with this Python on a compute node, so the checkout and
# its .venv must be on a filesystem the nodes share (docs/scale.md).
defaults:
  - submitit_slurm
  - _self_

partition: null              # your cluster's partition; null = the cluster's default
account: null
timeout_min: 120             # a preset=paper run (250k frames) took 35 min on 2 shared CPUs here
cpus_per_task: ${abn.sum:${train.num_workers},1}  # the learner + train.num_workers collector processes (3 by
                             # default); one value per launch: from train.num_workers as composed before the sweep
mem_gb: 8                    # ~1.7 GB per process measured here, plus the 10k-transition replay buffer
gpus_per_node: 0             # the DQN is small; CPU collection dominates
tasks_per_node: 1
nodes: 1
array_parallelism: 32        # jobs of one sweep running at the same time
max_num_timeout: 0           # resubmission after a timeout: see docs/scale.md before raising it
setup: []                    # shell lines run before the job, e.g. ["module load mesa"]
