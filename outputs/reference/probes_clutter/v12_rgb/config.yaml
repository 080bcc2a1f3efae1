seeds:
  train: 0
  periodic_eval: 1000000
  navigation: 2000000
  distill: 3000000
  segnet_train: 4000000
  segnet_val: 4100000
  explain: 5000000
env:
  input: rgb
  semantic_encoding: onehot
  subgoal_max_distance: 2.0
  max_depth: 5.0
  extra_sensors: []
  previous_action: 4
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
  camera_fov_deg: 120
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
    step: -0.05
    progress: geodesic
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
model:
  channels:
  - 16
  - 32
  - 32
  subgoal_channels: 8
  hidden: 128
train:
  frames: 638528
  max_minutes: 90
  num_workers: 2
  collector: multiasync
  ray:
    address: null
    num_cpus: null
    cpus_per_worker: 1
    start_timeout_s: 300
    runtime_env: null
  frames_per_batch: 64
  buffer_size: 50000
  batch_size: 64
  learning_starts: 2000
  updates_per_batch: 2
  lr: 0.00025
  gamma: 0.99
  n_steps: 3
  double_dqn: true
  loss: smooth_l1
  target_update: hard
  target_update_interval: 500
  soft_update_tau: 0.005
  grad_clip: 10.0
  eps_init: 0.9
  eps_end: 0.05
  eps_frames: 200000
  eval_every_frames: 25000
  eval_episodes: 20
  checkpoint_every_frames: 25000
  logger: csv
  torch_threads: 1
seed: ${seeds.train}
eval_seed: ${seeds.periodic_eval}
resume: null
