# The floor term and the leader's posture (docs/notes/guidance-studies.md "The floor term and the crouch"): leader 1
# on the four walking paths x 10 seeds, the defaults against the floor term only at the last steps
# (floor_max_step) and off, with the leader's pelvis height above its feet beside the skating:
#   lf ablate --config configs/ablate/walk_guidance_floor.yaml --out out/ablate/walk_floor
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
  # the turn term as this table was measured (on; off by default, walk_guidance_turn_jitter.yaml)
  - guidance.pace.turn_weight=1
  - guidance.pace.turn_max_step=0.35
  - text=two people walk together, one leading the other.
  - length=150
  - guidance.pace.leader=1
grid:
  - "trajectory = [configs/trajectories/walk/s_curve.csv] | [configs/trajectories/walk/figure_eight.csv] | [configs/trajectories/walk/spiral.csv] | [configs/trajectories/walk/zigzag.csv]"
variants:
  - "no guidance: guidance.pace.enabled=false; guidance.adapter.enabled=false"
  - "floor 0.25 at every step (as first measured): guidance.pace.floor_weight=0.25; guidance.pace.floor_max_step=100000"
  - "floor off: guidance.pace.floor_weight=0"
  - "floor 1 at the last step (the defaults since): guidance.pace.floor_weight=1; guidance.pace.floor_max_step=0"
  - "floor 0.25 at the last 3 steps: guidance.pace.floor_weight=0.25; guidance.pace.floor_max_step=2"
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
metrics: [avg_err_m, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, leader_pelvis_height_m, follower_foot_skating_ratio, penetration_ratio]
plot_axis: trajectory
