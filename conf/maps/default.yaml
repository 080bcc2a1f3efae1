# The attention-map figures written after distillation.
defaults:
  - schema                 # abn_torchrl.schemas: types and unknown keys at composition, ranges at start-up
  - _self_

sweep_images: 8            # images in the sub-goal sweep figure
sweep_distance_m: 1.0
gif_max_steps: 80          # frames per rollout GIF (one GIF per layout)
