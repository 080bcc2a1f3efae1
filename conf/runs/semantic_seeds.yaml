# The three committed semantic DQNs (preset=memory_margin, seeds 0, 100000 and 200000: v48, v52 and v60), each
# with its attention branch.
seed0:
  dqn: checkpoints/dqn_semantic.pt
  branch: checkpoints/attention_semantic.pt
seed1:
  dqn: checkpoints/dqn_semantic_seed1.pt
  branch: checkpoints/attention_semantic_seed1.pt
seed2:
  dqn: checkpoints/dqn_semantic_seed2.pt
  branch: checkpoints/attention_semantic_seed2.pt
