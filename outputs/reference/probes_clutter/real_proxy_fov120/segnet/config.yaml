seeds:
  train: 0
  periodic_eval: 1000000
  navigation: 2000000
  distill: 3000000
  segnet_train: 4000000
  segnet_val: 4100000
  explain: 5000000
env:
  input: semantic
  semantic_encoding: onehot
  subgoal_max_distance: 2.0
  max_depth: 5.0
  extra_sensors: []
  previous_action: false
  frame_stack: 1
  layout:
  - procedural
  - living_room
  - living_dining
  - bedroom_corridor
  appearance: sim
  image_size: 64
  max_steps: 300
  robot_radius: 0.22
  robot_height: 1.0
  forward_step: 0.25
  turn_deg: 22.5
  camera_height: 0.9
  camera_pitch_deg: 25.0
  camera_fov_deg: 120.0
  subgoal_radius: 0.2
  goal_radius: 0.5
  planning_margin: 0.18
  min_goal_distance: 2.5
  subgoal_spacing: 1.0
  planner_iterations: 5000
  planner_min_iterations: 400
  planner_time_limit: 2.0
  rewards:
    goal: 30.0
    crash: -5.0
    dist_scale: 4.0
    step: 0.0
    progress: euclidean
  jitter_m: 0.0
  jitter_deg: 0.0
  swap_prob: 0.0
  plan_on_nominal_layout: false
  clutter:
    min_count: 1
    max_count: 3
    blocking: 1
    kinds:
    - carton_box
    - laundry_basket
    - suitcase
    - pulled_out_chair
    - person
    lateral_m: 0.3
    near_path_m: 1.2
    keep_clear_m: 1.0
    reach_margin_m: 0.15
    max_tries: 30
  subgoal_track_radius: 0.0
real_proxy:
  env:
    appearance: real
    jitter_m: 0.1
    jitter_deg: 5.0
    plan_on_nominal_layout: true
  segnet: checkpoints/segnet.pt
segnet:
  channels:
  - 16
  - 32
  - 64
  convs_per_stage: 2
  train_images: 652
  val_images: 200
  train_seed: ${seeds.segnet_train}
  val_seed: ${seeds.segnet_val}
  frame_stride: 3
  yaw_jitter_deg: 20.0
  epochs: 40
  batch_size: 16
  lr: 0.001
  weight_decay: 0.0001
  track_val: true
  augment:
    flip: 0.5
    crop: 0.5
    crop_min_scale: 0.7
    contrast: 0.5
    contrast_range:
    - 0.6
    - 1.4
    noise: 0.5
    noise_std: 0.05
  grid_images: 6
seed: 0
torch_threads: 1
