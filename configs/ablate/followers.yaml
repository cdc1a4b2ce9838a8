# One leader and K followers (docs/guidance.md "A leader and several followers"): the leader on the
# walking S-curve, K = 1..4, 5 seeds, built-in model:
#   lf ablate --config configs/ablate/followers.yaml --out out/ablate/followers
kind: generate
base: configs/generate/builtin.yaml
set:
  # builtin.yaml's guidance when this table was measured: the paper's schedule with the x0 edit
  # stopped before the last step and that step steered (guidance.preset: walk, the defaults since,
  # also drops the skeleton term and plants the follower's feet; docs/guidance.md "Presets")
  - guidance.preset=paper
  - "guidance.pace.window=[0.7,0.01]"
  - guidance.pace.opt_steps=window
  - "guidance.pace.steer_window=[0,0]"
  - guidance.pace.steer_iters=2
  # the library's Pace defaults as these tables measured them (today's paper preset;
  # docs/notes/guidance-studies.md "Steering the leader's walk")
  - guidance.pace.window=[0.7,0.3]
  - guidance.pace.opt_steps=all
  - guidance.pace.steer_window=[0.5,0]
  - guidance.pace.steer_iters=0
  - guidance.adapter.num_steps=6   # the adapter as measured (6 runs x 30 iterations, lr 0.02; the defaults are 2 x 15, lr 0.04)
  - guidance.adapter.iters=30
  - guidance.adapter.lr=0.02
  # the floor term as this table was measured (at every step, 0.25; the default is 1 at the last step)
  - guidance.pace.floor_weight=0.25
  - guidance.pace.floor_max_step=100000
  - text=two people walk together, one leading the other.
  - trajectory=[configs/trajectories/walk/s_curve.csv]
grid:
  - "followers = 1 | 2 | 3 | 4"
seeds: [0, 1, 2, 3, 4]
metrics: [avg_err_m, leader_foot_skating_ratio, follower_foot_skating_ratio, follower_bone_length_std_m, penetration_frames, group_penetration_frames, group_max_penetration_m, group_leader_spread_m, sample_s]
plot_axis: followers
