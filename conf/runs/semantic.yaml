# The (DQN, attention branch) pairs to explain, by name: the committed semantic agent.
semantic:
  dqn: checkpoints/dqn_semantic.pt
  branch: checkpoints/attention_semantic.pt
