# python -m abn_torchrl.pipeline: every stage in order, results in one run folder.
defaults:
  - env: default
  - _self_

seed: 0
tour:
  layouts: [living_room, living_dining, bedroom_corridor]
  seeds: [0, 1]              # one follower episode per layout and seed
  image_size: 96             # ego views rendered for the figures
  frames_in_strip: 6

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}
  sweep:
    dir: outputs/multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}
  job:
    chdir: false
