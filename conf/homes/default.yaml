# The evaluation homes. seen: the hand-made homes the DQNs also train in (besides the procedural
# pool); unseen: hand-made homes no training config uses (evaluate refuses an agent trained in one).
defaults:
  - schema                 # abn_torchrl.schemas: types and unknown keys at composition, ranges at start-up
  - _self_

seen: [living_room, living_dining, bedroom_corridor]
unseen: [studio_flat, kitchen_diner, hall_office]
