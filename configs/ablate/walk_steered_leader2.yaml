# The built-in model as configs/generate/builtin.yaml ships it (docs/guidance.md "Steering the
# leader's walk"): leader 2 on the four gentle walking paths of configs/trajectories/walk/gentle/
# (5 m at 1.0-1.1 m/s, turns a walker takes at that pace; scripts/make_walk_paths.py --gentle),
# x 10 seeds: the same samples text only, with the library's Pace defaults (an x0 edit at every
# step) and with builtin.yaml's guidance block. About 3 min on 2 cores:
#   lf ablate --config configs/ablate/walk_steered_leader2.yaml --out out/eval_builtin/walk_steered_leader2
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
  - guidance.pace.leader=2
grid:
  - "trajectory = [configs/trajectories/walk/gentle/arc_left.csv] | [configs/trajectories/walk/gentle/wide_s_left.csv] | [configs/trajectories/walk/gentle/corner_left.csv] | [configs/trajectories/walk/gentle/lane_change_left.csv]"
variants:
  - "no guidance: guidance.pace.enabled=false; guidance.adapter.enabled=false"
  - "x0 edit at every step (library defaults): guidance.pace.window=[0.7,0.3]; guidance.pace.opt_steps=all; guidance.pace.steer_window=[0.5,0]; guidance.pace.steer_iters=0"
  - "steered (builtin.yaml):"
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
metrics: [avg_err_m, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, follower_foot_skating_ratio, penetration_ratio, sample_s]
plot_axis: trajectory
