# The caption decides whether the steered leader steps (docs/guidance.md "Steering the leader's
# walk"): builtin.yaml's steered guidance, leader 1, the four gentle paths and the full-size S-curve
# (1.48 m/s), seeds 0-2, with the caption of the earlier demo and with builtin.yaml's. About 3 min:
#   lf ablate --config configs/ablate/walk_steered_caption.yaml --out out/eval_builtin/walk_steered_caption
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
  - guidance.pace.leader=1
grid:
  - "trajectory = [configs/trajectories/walk/gentle/arc.csv] | [configs/trajectories/walk/gentle/wide_s.csv] | [configs/trajectories/walk/gentle/corner.csv] | [configs/trajectories/walk/gentle/lane_change.csv] | [configs/trajectories/walk/s_curve.csv]"
variants:
  - "earlier demo caption: text=two people walk together, one leading the other."
  - "builtin.yaml's caption:"
seeds: [0, 1, 2]
metrics: [avg_err_m, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, penetration_ratio, sample_s]
plot_axis: trajectory
