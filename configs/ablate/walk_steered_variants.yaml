# Which steering the built-in model's preset uses (docs/notes/guidance-studies.md "Steering the leader's walk"):
# leader 1 on the four gentle walking paths, builtin.yaml's caption, seeds 0-2: steering alone
# (no x0 edit) against the x0 edit inside the window followed by steering, at 4 or 8 or all of
# the steps of t/T <= 0.3, 1 or 2 gradient steps each, through the CFG pair or the conditional
# branch alone (pace.steer_branch). About 12 min on 2 cores:
#   lf ablate --config configs/ablate/walk_steered_variants.yaml --out out/eval_builtin/walk_steered_variants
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
  # the library's Pace defaults underneath (each variant sets its own steering)
  - guidance.pace.window=[0.7,0.3]
  - guidance.pace.opt_steps=all
  - guidance.pace.steer_window=[0.5,0]
  - guidance.pace.steer_iters=0
  - guidance.pace.leader=1
grid:
  - "trajectory = [configs/trajectories/walk/gentle/arc.csv] | [configs/trajectories/walk/gentle/wide_s.csv] | [configs/trajectories/walk/gentle/corner.csv] | [configs/trajectories/walk/gentle/lane_change.csv]"
variants:
  - "steered only, 2 x 1.0 at 4 of t/T <= 0.5, adapter off: guidance.pace.steer_iters=2; guidance.pace.steer_num_steps=4; guidance.pace.opt_iters=0; guidance.pace.window=[0,0]; guidance.adapter.enabled=false"
  - "window edit, then 2 x at 4 of t/T <= 0.3, adapter off: guidance.pace.steer_iters=2; guidance.pace.steer_num_steps=4; guidance.pace.opt_steps=window; guidance.pace.steer_window=[0.3,0]; guidance.adapter.enabled=false"
  - "window edit, then 2 x at 4 of t/T <= 0.3: guidance.pace.steer_iters=2; guidance.pace.steer_num_steps=4; guidance.pace.opt_steps=window; guidance.pace.steer_window=[0.3,0]"
  - "window edit, then 2 x at all of t/T <= 0.3, adapter off: guidance.pace.steer_iters=2; guidance.pace.opt_steps=window; guidance.pace.steer_window=[0.3,0]; guidance.adapter.enabled=false"
  - "window edit, then 1 x at all: guidance.pace.steer_iters=1; guidance.pace.opt_steps=window; guidance.pace.steer_window=[0.3,0]"
  - "window edit, then 2 x at 8: guidance.pace.steer_iters=2; guidance.pace.steer_num_steps=8; guidance.pace.opt_steps=window; guidance.pace.steer_window=[0.3,0]"
  - "window edit, then 1 x at 8: guidance.pace.steer_iters=1; guidance.pace.steer_num_steps=8; guidance.pace.opt_steps=window; guidance.pace.steer_window=[0.3,0]"
  - "window edit, then 2 x at all, cond branch: guidance.pace.steer_iters=2; guidance.pace.opt_steps=window; guidance.pace.steer_window=[0.3,0]; guidance.pace.steer_branch=cond"
  - "window edit, then 2 x at 8, cond branch: guidance.pace.steer_iters=2; guidance.pace.steer_num_steps=8; guidance.pace.opt_steps=window; guidance.pace.steer_window=[0.3,0]; guidance.pace.steer_branch=cond"
seeds: [0, 1, 2]
metrics: [avg_err_m, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, penetration_ratio, sample_s]
plot_axis: trajectory
