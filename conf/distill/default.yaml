# The attention-branch distillation (see docs/attention.md).
defaults:
  - schema                 # abn_torchrl.schemas: types and unknown keys at composition, ranges at start-up
  - _self_

frames: 20000              # states collected by running the DQN
epsilon: 0.05              # random actions while collecting, for coverage (labels stay the DQN's argmax)
val_fraction: 0.1          # share of episodes held out for validation
epochs: 100                # the paper's schedule: SGD + momentum, lr 0.1, /10 at epochs 50 and 75
milestones: [50, 75]
lr: 0.1
momentum: 0.9
weight_decay: 1.0e-4
temperature: 0.0           # 0: the one-hot argmax of the DQN's Q-values is the label (the paper's L_ab); > 0: KL to
                           # softmax(Q / temperature) (policy distillation; docs/attention.md: T = 1 adds 1.6 points at most)
batch_size: 128
hidden: [32]               # 3x3 conv widths before the 1x1 conv to one channel per action (docs/attention.md: deeper agrees more, points worse)
map_variant: mean          # mean (the paper's) | action (the chosen action's channel)
