# NavQNetwork: conv trunk (5x5/2, 3x3/2, 3x3/2) -> + sub-goal maps (1x1 conv + sigmoid) -> conv + FC head
defaults:
  - schema                 # abn_torchrl.schemas: types and unknown keys at composition, ranges at start-up
  - _self_

channels: [16, 32, 32]
subgoal_channels: 8
hidden: 128
dueling: false             # true: the head ends in value and advantage streams, Q = V + A - mean(A) (Wang et al. 2016)
