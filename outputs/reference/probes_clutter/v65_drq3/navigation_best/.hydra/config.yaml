seeds:
  train: 0
  periodic_eval: 1000000
  navigation: 2000000
  distill: 3000000
  segnet_train: 4000000
  segnet_val: 4100000
  explain: 5000000
  demos: 6000000
env:
  input: semantic
  semantic_encoding: onehot
  subgoal_max_distance: 2.0
  max_depth: 5.0
  extra_sensors: []
  previous_action: false
  frame_stack: 1
  stall_meter: 0
  layout:
  - procedural
  - living_room
  - living_dining
  - bedroom_corridor
  appearance: sim
  image_size: 64
  max_steps: 300
  robot_radius: 0.22
  collision_margin: 0.0
  robot_height: 1.0
  forward_step: 0.25
  turn_deg: 22.5
  camera_height: 0.9
  camera_pitch_deg: 25.0
  camera_fov_deg: 60.0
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
    proximity: 0.0
    proximity_m: 0.15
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
    walkers: 0
    walker_span_m: 1.6
    walker_speed_m: 0.1
  subgoal_track_radius: 0.0
  obstacle_memory: 0
  obstacle_memory_range: 2.0
  obstacle_memory_map: false
  replay_failed: 0.0
real_proxy:
  env:
    appearance: real
    jitter_m: 0.1
    jitter_deg: 5.0
    plan_on_nominal_layout: true
  segnet: checkpoints/segnet.pt
homes:
  seen:
  - living_room
  - living_dining
  - bedroom_corridor
  unseen:
  - studio_flat
  - kitchen_diner
  - hall_office
checkpoint: /work/runs/v65_drq3/checkpoints/best.pt
ensembles: {}
baselines: []
columns:
- seen
- unseen
- real
env_overrides: {}
reliance:
  max_distance_m: 1.5
  min_pixels: 8
trials: 50
epsilon: 0.0
real_trials_in_table: 10
seed: ${seeds.navigation}
trajectory_plots_per_layout: 2
torch_threads: 1
