# python -m abn_torchrl.train_segnet [segnet=quick] [segnet.epochs=N]: the real proxy's SegNet.
defaults:
  - seeds: default           # every stage's episode seeds (conf/seeds)
  - env: default             # the views' camera, layouts and image size (the DQN's: 64 px)
  - real_proxy: default      # ... in the held-out real look with its layout shifts
  - segnet: default
  - _self_

seed: 0                      # weight init, batch order and augmentation draws
torch_threads: 1

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_train_segnet
  job:
    chdir: false
