# DQN training (python -m abn_torchrl.train_dqn). Frames are env steps summed over workers.
defaults:
  - schema                 # abn_torchrl.schemas: types and unknown keys at composition, ranges at start-up
  - _self_

frames: 300000
init_from: null              # a dqn checkpoint (a run's or an exported agent's) whose network weights this run starts
                             # from: fine-tuning on this config's task, with a fresh optimiser, epsilon schedule, replay
                             # buffer and frame count; the network must be this config's (model.*, env input and size)
max_minutes: null            # stop (evaluate, checkpoint) once training has run this long, whatever train.frames says
num_workers: 2               # collector workers (one SAPIEN scene each); 1 with multisync = in-process Collector
collector: multiasync        # multiasync (workers collect while the learner updates) | multisync (processes on this machine) | ray (torchrl's RayCollector, docs/scale.md)
ray:                         # used by collector=ray: one Ray actor per worker
  address: null              # null: start Ray in this process; "auto" or "ray://<head>:10001": join that cluster
  num_cpus: null             # CPUs of a Ray started here (null: all of this machine's)
  cpus_per_worker: 1         # Ray CPUs reserved by each collector actor
  start_timeout_s: 300       # the actors' CPUs must be free within this, else an error (never an endless wait)
  runtime_env: null          # for a cluster, e.g. {working_dir: ., excludes: [outputs, checkpoints, .venv]}
frames_per_batch: 64         # collected per iteration, over all workers
buffer_size: 10000           # the paper's replay buffer of 1e4 transitions
replay_images: uint8         # uint8 (a quarter of the memory: exact for rgb and semantic, depth in 1/255 steps) | float32
image_shift: 0               # > 0: DrQ (Kostrikov et al. 2021): every replayed image (and next image, independently)
                             # shifted by up to this many pixels, edges repeated (DrQ: 4 at 84 px); 0: off, the paper's
batch_size: 64
learning_starts: 2000        # frames collected before the first update
sequence_length: 16          # a recurrent network (model.recurrent_hidden > 0) replays sequences of this many consecutive
                             # transitions of one worker, batch_size / sequence_length of them per batch, from the hidden
                             # state stored at collection (R2D2's stored state)
sequence_warmup: 4           # of those, the first ones only warm the hidden state up: no loss on them (R2D2's burn-in)
sequence_replay: false       # true: a one-frame network replays such sequences too (the recurrent recipe's batches
                             # without its GRU: the control for what the GRU adds)
updates_per_batch: 2         # optimiser steps per collected batch
lr: 5.0e-4
gamma: 0.99
n_steps: 1                   # n-step returns (torchrl MultiStepTransform per worker stream); 1: one-step TD as the paper
double_dqn: true
prioritized_replay: false    # true: replay in proportion to the TD error (Schaul et al. 2016; abn_torchrl.data.ProportionalSampler)
priority_alpha: 0.3          # exponent of the priority, DQNLoss's squared TD error: 0.3 is the paper's 0.6 on |TD|; 0: uniform
priority_beta: 0.5           # importance-sampling exponent of the loss weights (1: full correction of the bias)
loss: smooth_l1              # l2 | smooth_l1 | l1
target_update: hard          # hard | soft
target_update_interval: 500  # optimiser steps between hard target copies
soft_update_tau: 0.005
grad_clip: 10.0
# The paper: "epsilon is linearly decreased from 0.1 to 0.9 until 8e4 episodes". Read as the
# greedy probability rising from 0.1 to 0.9, i.e. the exploration epsilon falling 0.9 -> 0.1
# (see docs/dqn.md); annealed over frames here.
eps_init: 0.9
eps_end: 0.1
eps_frames: 100000
eval_every_frames: 25000
eval_episodes: 10
select_top_k: 0              # > 0: keep the k best periodically evaluated checkpoints and, at the end, re-evaluate them
select_episodes: 50          # on this many fresh episodes: the best of them becomes best.pt (0: best.pt is the best periodic one)
select_last: true            # the final weights join that re-evaluation whatever their periodic score (v34's last
                             # checkpoint scored 38/50 held out, its best.pt 30/50)
checkpoint_every_frames: 25000
save_replay: true            # dump the replay buffer beside every dqn.pt (checkpoints/replay_buffer/), so a resume replays
                             # what the run had stored: 1.25 GB and ~2.5 s per dump for the clutter recipe's 50 000 (benchmarks/replay_checkpoint.py)
stall_limit: 0               # K > 0: a training episode ends once the robot has stayed K steps within 0.5 m, with
stall_penalty: -15.0         # this added to the reward (a stall then costs what a crash does); evaluation is unchanged
demos:                       # DQfD (Hester et al. 2018): a scripted teacher's driving as demonstrations
  frames: 0                  # > 0: this many teacher steps in the training env (seeds.demos), collected before training
  teacher: oracle            # oracle: plans on the true map from the first step (v29's); replanner: plans on the map
                             # plus the clutter its camera has seen, again at each new sighting (what the agent could
                             # know); geodesic: the shortest way on that map from any pose (train.teacher_labels')
  ratio: 0.25                # share of every replayed batch drawn from them (Ape-X DQfD's 0.25); 0: pre-training only
  margin: 0.8                # large-margin loss: the teacher's action must beat every other by this (DQfD's 0.8)
  weight: 1.0                # of the large-margin loss, added to the TD loss on the demonstrations (DQfD's 1.0)
  pretrain_updates: 0        # optimiser steps on the demonstrations alone before the first collection
teacher_labels:              # DAgger-style labels: the geodesic teacher's action in every state the agent visits
  weight: 0.0                # > 0: this x the large-margin loss toward that action, on every replayed transition
  margin: 0.8                # the teacher's action must beat every other by this
  anneal_frames: 0           # > 0: the weight falls linearly to 0 at this many frames (kickstarting); 0: constant
  forward_tolerance_m: 0.0   # the teacher drives on while its heading's step lands within this of the best one's (0:
                             # it re-aims at every step; 0.05: v25 agrees with it on 0.615 of its states, not 0.525)
td_weight: 1.0               # of DQNLoss's TD loss; 0 with constant labels: the labels alone train the network (pure
                             # DAgger, Ross et al. 2011), the imitation bound of what the agent's inputs can drive by
logger: csv                  # csv | tensorboard
torch_threads: 1             # per process; 2 CPUs are shared with the collector workers
