# The navigation env (abn_torchrl.envs.HomeNavEnv + transforms). Units: metres, degrees.
defaults:
  - schema                 # abn_torchrl.schemas: types and unknown keys at composition, ranges at start-up
  - _self_

input: semantic              # rgb | depth | semantic | blind (no camera: a constant image): the one image the network sees
semantic_encoding: onehot    # onehot | color: how class ids become a 3-channel image
subgoal_max_distance: 2.0    # sub-goal distance mapped to 1 by the sub-goal encoding
max_depth: 5.0               # depth mapped to 1 in the depth input
extra_sensors: []            # more cameras to render beside the input one (e.g. [rgb] for videos)
previous_action: false       # true (or K): the one-hot of the last action (of the last K, newest first) joins the sub-goal vector
frame_stack: 1               # K > 1: the network image is the last K frames (K * C channels, the Atari DQN's stack)
stall_meter: 0               # K > 0: how long the robot has stayed within 0.5 m, in units of K steps (capped at 1), joins
                             # the sub-goal vector: a turning-in-place loop changes the input on every pass (0: off)
layout: [procedural, living_room, living_dining, bedroom_corridor]  # scene names in conf/scene/ or YAML paths, one drawn
                             # per episode (a generator, e.g. procedural, stands for its pool of homes)
appearance: sim              # sim (training look) | real (held-out look)
image_size: 64
max_steps: 300               # truncation: the longest detours need < 150 steps; a robot spinning in place stops sooner
robot_radius: 0.22           # HSR base footprint
collision_margin: 0.0        # > 0 (training only; evaluation uses 0): a forward step sweeping nearer an obstacle than robot_radius + this crashes
robot_height: 1.0            # furniture parts below this height are obstacles
forward_step: 0.25
turn_deg: 22.5
camera_height: 0.9
camera_pitch_deg: 25.0
camera_fov_deg: 60.0
subgoal_radius: 0.2          # a sub-goal counts as reached within this distance
goal_radius: 0.5             # the final goal (success) within this distance, as in the paper
planning_margin: 0.18        # RRT* plans in the map inflated by robot_radius + this
min_goal_distance: 2.5       # sampled start and goal are at least this far apart
subgoal_spacing: 1.0         # consecutive sub-goals at most this far apart
planner_iterations: 5000     # RRT* iteration cap (reproducible stop)
planner_min_iterations: 400  # once a path exists, RRT* refines it up to this many iterations
planner_time_limit: 2.0      # seconds, a guard only
rewards:
  goal: 30.0                 # r_goal: reaching a sub-goal (and the goal)
  crash: -5.0                # r_crash: a forward step into an obstacle (episode ends)
  dist_scale: 4.0            # r_dist = dist_scale * (d_before - d_after) on forward steps
  step: 0.0                  # added on every step
  progress: euclidean        # the d of r_dist: euclidean (the paper's) | geodesic (round the true map's obstacles, clutter included)
  proximity: 0.0             # < 0: this x max(0, 1 - gap / proximity_m) on every step ending nearer an obstacle than proximity_m
  proximity_m: 0.15          # the gap (robot to the true map's nearest obstacle, clutter included) where that starts
jitter_m: 0.0                # per-episode furniture jitter (uniform +-), 0 = fixed layout
jitter_deg: 0.0
swap_prob: 0.0               # per-episode swap of same-kind furniture
plan_on_nominal_layout: false  # plan on the layout file's furniture, collide with the shifted one (the real proxy's)
clutter:                     # unmapped obstacles added after planning: on no map, so only the camera sees them
  min_count: 1               # items per episode, uniform in [min_count, max_count]; max_count: 0 turns clutter off
  max_count: 3
  blocking: 1                # this many stand on the planned path (the robot driving the path would hit them)
  kinds: [carton_box, laundry_basket, suitcase, pulled_out_chair, person]
  lateral_m: 0.3             # a blocking item's centre within this of the path (and the robot driving the path touches it)
  near_path_m: 1.2           # the other items' centres within this of the path
  keep_clear_m: 1.0          # no item within this of the start or the goal
  reach_margin_m: 0.15       # the goal stays reachable through gaps of 2 * (robot_radius + this): 0.74 m, wide
                             # enough for 0.25 m steps and 22.5 deg turns (0.04 left gaps no agent passed)
  max_tries: 30              # clutter draws per planned episode before start and goal are redrawn
  walkers: 0                 # this many more persons walk across the planned path during the episode (0: all stand still)
  walker_span_m: 1.6         # a walker paces back and forth across the path over half to all of this, centred on it
  walker_speed_m: 0.1        # metres per env step (the robot's forward step is 0.25); it waits while its next
                             # position would touch the robot
replay_failed: 0.0           # > 0 (training only; evaluation uses 0): the probability that a reset replays the oldest
                             # episode this env failed and has not replayed since (Prioritized Level Replay, failure
                             # as the score); 0: off, the episode stream alone
subgoal_track_radius: 0.0    # > 0: a sub-goal also counts as passed once the robot, within this of the path, has driven
                             # past it along the path (0: off, see docs/env.md "Sub-goal tracking")
subgoal_lookahead: 0         # > 0: the network also sees this many sub-goals after the current one (angle, distance each,
                             # the goal repeated past the path's end): where the path resumes past an obstacle; 0: off
obstacle_memory: 0           # > 0: this many bearing bins of what the camera's earlier views hit (a remembered range scan,
                             # docs/env.md "Obstacle memory") join the sub-goal vector; 0: off (the paper's agent)
obstacle_memory_range: 2.0   # metres: the farthest remembered obstacle that counts
obstacle_memory_map: false   # true: the memory starts each episode with the planner's map (walls, mapped furniture), so
                             # the camera adds only the clutter; with env.input=blind the memory is the map alone
