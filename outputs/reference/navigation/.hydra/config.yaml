env:
  input: semantic
  semantic_encoding: onehot
  subgoal_max_distance: 2.0
  max_depth: 5.0
  extra_sensors: []
  layout:
  - living_room
  - living_dining
  - bedroom_corridor
  appearance: sim
  image_size: 64
  max_steps: 500
  robot_radius: 0.22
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
  jitter_m: 0.0
  jitter_deg: 0.0
  swap_prob: 0.0
checkpoint:
- outputs/train/rgb_seed0/checkpoints/best.pt
- outputs/train/depth_seed0/checkpoints/best.pt
- outputs/train/semantic_seed0/checkpoints/best.pt
trials: 50
seed: 2000000
trajectory_plots_per_layout: 2
torch_threads: 1
