# Three semantic DQNs trained with preset=paper and seeds 0, 1, 2, each with its attention branch.
seed0:
  dqn: checkpoints/dqn_semantic.pt
  branch: checkpoints/attention_semantic.pt
seed1:
  dqn: checkpoints/dqn_semantic_seed1.pt
  branch: checkpoints/attention_semantic_seed1.pt
seed2:
  dqn: checkpoints/dqn_semantic_seed2.pt
  branch: checkpoints/attention_semantic_seed2.pt
