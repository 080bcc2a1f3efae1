# python -m abn_torchrl.real_demo: the paper's Fig. 7 in the real proxy (RGB -> SegNet -> DQN, attention map).
defaults:
  - seeds: default           # every stage's episode seeds (conf/seeds)
  - real_proxy: default      # the real proxy and its SegNet (real_proxy.segnet)
  - homes: default           # the seen homes, where the real proxy runs
  - _self_

dqn_checkpoint: checkpoints/dqn_semantic.pt          # a sim-trained semantic DQN
attention_checkpoint: checkpoints/attention_semantic.pt  # its attention branch
layouts: ${homes.seen}       # one rollout GIF per layout
seed: ${seeds.navigation}    # layout i runs episode seed + i: held out like the navigation trials
max_steps: 80                # frames per GIF at most
map_variant: mean            # the paper's map: mean over the action channels
fps: 4
torch_threads: 1

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_real_demo
  job:
    chdir: false
