# NavQNetwork: conv trunk (5x5/2, 3x3/2, 3x3/2) -> + sub-goal maps (1x1 conv + sigmoid) -> conv + FC head
defaults:
  - schema                 # abn_torchrl.schemas: types and unknown keys at composition, ranges at start-up
  - _self_

channels: [16, 32, 32]
subgoal_channels: 8
hidden: 128
recurrent_hidden: 0        # > 0: a GRU of this many units before the last layer (DRQN, Hausknecht & Stone 2015), trained on
                           # replayed sequences (train.sequence_length); 0: the paper's one-frame network
recurrent_skip: false      # true: the last layer also reads the hidden layer the GRU reads (v42); false: the GRU's
                           # output alone, as DRQN (v41, the recurrent run that learned; docs/dqn.md)
dueling: false             # true: the head ends in value and advantage streams, Q = V + A - mean(A) (Wang et al. 2016)
