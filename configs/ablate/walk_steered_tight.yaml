# Steering on the tight curves (docs/notes/guidance-studies.md "Steering the leader's walk"): the four walking
# paths scaled to 1.0 m/s (configs/trajectories/walk/slow/*_1.0.csv: loops of 0.2-0.7 m radius,
# lateral acceleration to 4 m/s^2), leader 1, builtin.yaml's caption, adapter off, seeds 0-2: the
# x0 edit at every step, steering alone, the x0 edit in the window followed by steering, and
# builtin.yaml's guidance (the last step steered). About 6 min:
#   lf ablate --config configs/ablate/walk_steered_tight.yaml --out out/eval_builtin/walk_steered_tight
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
  - guidance.pace.window=[0.7,0.3]
  - guidance.pace.opt_steps=all
  - guidance.pace.steer_window=[0.5,0]
  - guidance.pace.steer_iters=0
  - guidance.pace.leader=1
  - guidance.adapter.enabled=false
grid:
  - "trajectory = [configs/trajectories/walk/slow/s_curve_1.0.csv] | [configs/trajectories/walk/slow/figure_eight_1.0.csv] | [configs/trajectories/walk/slow/spiral_1.0.csv] | [configs/trajectories/walk/slow/zigzag_1.0.csv]"
variants:
  - "no guidance: guidance.pace.enabled=false"
  - "x0 edit at every step (library defaults):"
  - "steered only, 2 x at 4 of t/T <= 0.5: guidance.pace.steer_iters=2; guidance.pace.steer_num_steps=4; guidance.pace.opt_iters=0; guidance.pace.window=[0,0]"
  - "window edit, then 2 x at all of t/T <= 0.3 (the first preset): guidance.pace.steer_iters=2; guidance.pace.opt_steps=window; guidance.pace.steer_window=[0.3,0]"
  - "x0 edit down to t/T = 0.01, the last step steered (builtin.yaml): guidance.pace.window=[0.7,0.01]; guidance.pace.opt_steps=window; guidance.pace.steer_window=[0,0]; guidance.pace.steer_iters=2"
seeds: [0, 1, 2]
metrics: [avg_err_m, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, sample_s]
plot_axis: trajectory
