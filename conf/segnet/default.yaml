# The real proxy's SegNet and its training (see docs/sim_to_real.md).
defaults:
  - schema                 # abn_torchrl.schemas: types and unknown keys at composition, ranges at start-up
  - _self_

channels: [16, 32, 64]       # encoder stage widths (3 max-pools: 64 px -> 8 px); the decoder mirrors them
convs_per_stage: 2           # conv-BN-ReLU blocks per stage
train_images: 652            # the paper's 652 annotated images, rendered from the real proxy with labels
val_images: 200              # held-out real-proxy views (other episodes); the same poses in sim give the sim score
train_seed: ${seeds.segnet_train}  # episode seeds train_seed, +1, ...: disjoint from every DQN and navigation seed
val_seed: ${seeds.segnet_val}
frame_stride: 3              # every 3rd pose of a follower trajectory
yaw_jitter_deg: 20.0         # heading turned by up to +-20 deg from the follower's: views off the path too
epochs: 40
batch_size: 16
lr: 1.0e-3                   # Adam
weight_decay: 1.0e-4
track_val: false             # also score the held-out set after every epoch (slower; the model is never chosen by it)
augment:                     # the paper's augmentations, each drawn per image
  flip: 0.5                  # horizontal flip
  crop: 0.5                  # random crop, resized back
  crop_min_scale: 0.7        # crop side >= 70 % of the image side
  contrast: 0.5              # contrast change around the image mean
  contrast_range: [0.6, 1.4]
  noise: 0.5                 # added Gaussian noise
  noise_std: 0.05            # std drawn uniformly in [0, noise_std]
grid_images: 6               # images per set in segnet_predictions.png
