# python -m abn_torchrl.evaluate checkpoint=PATH [trials=50] [seed=S] [columns=[seen,unseen,real]] [+env_overrides.KEY=V]
# Each checkpoint runs in its own env config, with the task of env (env.clutter, env.subgoal_track_radius)
# and env_overrides set over it, in the seen and the unseen homes (conf/homes), and in the real proxy
# (conf/real_proxy: held-out look, layout shifts, noisy sensors, SegNet semantics) in the seen homes.
defaults:
  - seeds: default           # every stage's episode seeds (conf/seeds)
  - env: default
  - real_proxy: default
  - homes: default
  - _self_

checkpoint: ???              # a dqn checkpoint (or its run folder), or a list of them for one table
ensembles: {}                # NAME: [CHECKPOINT, ...]: one more row per name, acting on the mean of those DQNs'
                             # Q-values (members trained in one env config but for env.rewards and env.collision_margin)
baselines: [follower, oracle]  # scripted rows without a checkpoint: follower = the sub-goal follower (the paper's map
                               # alone, blind); oracle = plans on the true map, clutter included (upper bound);
                               # replanner = plans on the map plus the clutter its camera has seen (a classical stack
                               # with a perfect detector); geodesic = the shortest way on that map from any pose;
                               # occupancy = plans on the map plus what its camera's 3-D points hit (no detector)
columns: [seen, unseen, real]  # seen / unseen homes in the sim look; real: the real proxy in the seen homes
env_overrides: {}            # env keys set over every checkpoint's own env config and the baselines' (e.g.
                             # +env_overrides.max_steps=500); the keys the network reads, and the look, are refused
reliance:                    # camera reliance, on the seen column's trials: of the states with clutter in view
  max_distance_m: 1.5        # nearer than this, the share whose greedy action changes when the same pose
  min_pixels: 8              # is rendered without the clutter
trials: 50                   # the paper's 50 simulated trials, per column
epsilon: 0.0                 # > 0: each step's action is random with this probability (the Nature DQN evaluated at 0.05);
                             # seeded by the episode seed; the agents' names end in _eps<epsilon>; baselines stay scripted
real_trials_in_table: 10     # Table I's Real column counts the first 10 real-proxy trials (the paper's 10 real
                             # runs); navigation.md also gives every trial of both columns
seed: ${seeds.navigation}    # held-out episode seeds seed, seed+1, ... (the same in both columns): disjoint from
                             # training, the training runs' periodic evaluation and the SegNet's views (conf/seeds)
trajectory_plots_per_layout: 2
torch_threads: 1

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}_evaluate
  job:
    chdir: false
