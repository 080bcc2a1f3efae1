# Where every stage's episodes start: a stage runs episodes seed, seed + 1, ... from its value here,
# so the ranges must stay disjoint (checked at start-up: strictly increasing in this order; evaluate
# and the pipeline also check the actual ranges against the agents' training runs).
defaults:
  - schema                 # abn_torchrl.schemas: types and unknown keys at composition, ranges at start-up
  - _self_

train: 0                     # DQN training (seed + frames done + worker)
periodic_eval: 1000000       # the training runs' periodic evaluation
navigation: 2000000          # the held-out navigation trials (evaluate, real_demo, the pipeline)
distill: 3000000             # the attention branch's dataset
segnet_train: 4000000        # the SegNet's training views
segnet_val: 4100000          # the SegNet's held-out views
explain: 5000000             # explanation quality (+200000 ground truth, +500000 the sanity check's retraining)
demos: 6000000               # the oracle's demonstrations for DQfD (train.demos; one episode stream from here)
