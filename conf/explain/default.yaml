# Explanation quality (python -m abn_torchrl.explain; see docs/explain.md).
defaults:
  - schema                 # abn_torchrl.schemas: types and unknown keys at composition, ranges at start-up
  - _self_

states: 1000               # held-out states per DQN, visited by running it
max_states_per_episode: 40 # at most this many of one episode, evenly spaced (a greedy loop is one long episode)
collected_frames: 4000     # consecutive frames run to pick them from (at most 500 or a multiple of 500)
epsilon: 0.05              # random actions while visiting them, for coverage (the DQN's greedy action is explained)
methods: [attention, attention_action, visual_backprop, grad_cam, smoothgrad, integrated_gradients, perturbation, edges, random]
step: 128                  # pixels moved per deletion / insertion step (of 64 x 64 = 4096: 32 steps)
temperature: 1.0           # RISE's probability score: softmax(Q / temperature) at the original action
bootstrap: 2000            # resamples for the 95 % intervals
examples: 6                # states in the grid of example maps
smoothgrad_samples: 16
smoothgrad_noise: 0.15     # noise std in image units (inputs are in [0, 1])
ig_steps: 32
perturbation_sigma: 5.0    # Greydanus et al.: a Gaussian mask of sigma 5 px ...
perturbation_blur_sigma: 3.0  # ... blends in the image blurred with sigma 3 px ...
perturbation_stride: 4     # ... centred every 4 px
sanity:
  states: 200              # held-out states whose maps are compared with the randomised model's
  draws: 10                # re-initialisations of the branch (torch seeds seed, seed + 1, ...): one draw's |rho| ranged
                           # 0.17-0.78 on one agent (benchmarks/sanity_inheritance.py), so the test reports their median
  frames: 5000             # states to retrain a branch on the DQN with a randomised trunk (at most 500 or a multiple of 500)
  epochs: 30               # with distill's optimiser settings
  milestones: [15, 22]     # lr / 10 at these epochs (increasing, below epochs)
ground_truth:              # decisive clutter items: the same pose rendered without one item flips the greedy action
  states: 500              # decisive (state, item) rows per DQN (fewer if max_episodes runs out first)
  max_distance_m: 1.5      # an item is tested when at least min_pixels of it are nearer than this
  min_pixels: 8
  max_per_episode: 20      # rows per episode at most: a greedy loop in front of a box repeats one pose
  max_episodes: 300
  dilation: 2              # pointing game: the item's mask grown by this many pixels
