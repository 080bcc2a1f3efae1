# The real-room stand-in (see docs/sim_to_real.md): env keys set over an agent's own sim env config.
# Never used to train a DQN; the SegNet's training images come from it, on their own episode seeds.
env:
  appearance: real           # held-out textures, colours and light; camera noise; depth sensor model
  jitter_m: 0.1              # small layout shifts: furniture moved up to +-0.1 m per episode
  jitter_deg: 5.0            # and turned up to +-5 deg
  plan_on_nominal_layout: true  # start, goal and sub-goals from the nominal map, as a real robot's planner:
                                # the furniture is elsewhere, so the camera has to see it (collisions are real)
segnet: checkpoints/segnet.pt  # semantic agents read SegNet(real RGB), never the simulator's labels
