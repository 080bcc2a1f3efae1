# A short SegNet training for the quick pipeline (make run): fewer images and epochs.
defaults:
  - default
  - _self_
train_images: 200
val_images: 60
epochs: 10
