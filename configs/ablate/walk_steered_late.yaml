# How late the x0 edit may run (docs/notes/guidance-studies.md "Steering the leader's walk"): leader 1 on the four
# gentle paths, builtin.yaml's caption, seeds 0-2; the x0 edit inside the window down to t/T = lo,
# then steering (2 or 1 gradient steps) at the steps below it, or none. About 8 min on 2 cores:
#   lf ablate --config configs/ablate/walk_steered_late.yaml --out out/eval_builtin/walk_steered_late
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
  - guidance.pace.opt_steps=window
  - guidance.pace.steer_iters=2
grid:
  - "trajectory = [configs/trajectories/walk/gentle/arc.csv] | [configs/trajectories/walk/gentle/wide_s.csv] | [configs/trajectories/walk/gentle/corner.csv] | [configs/trajectories/walk/gentle/lane_change.csv]"
variants:
  - "edit to 0.3, steer 2 x at all 16 below: guidance.pace.window=[0.7,0.3]; guidance.pace.steer_window=[0.3,0]"
  - "edit to 0.2, steer 2 x below: guidance.pace.window=[0.7,0.2]; guidance.pace.steer_window=[0.2,0]"
  - "edit to 0.15, steer 2 x below: guidance.pace.window=[0.7,0.15]; guidance.pace.steer_window=[0.15,0]"
  - "edit to 0.1, steer 2 x at the 6 below: guidance.pace.window=[0.7,0.1]; guidance.pace.steer_window=[0.1,0]"
  - "edit to 0.1, steer 2 x at 3 of them: guidance.pace.window=[0.7,0.1]; guidance.pace.steer_window=[0.1,0]; guidance.pace.steer_num_steps=3"
  - "edit to 0.1, steer 1 x at the 6 below: guidance.pace.window=[0.7,0.1]; guidance.pace.steer_window=[0.1,0]; guidance.pace.steer_iters=1"
  - "edit to 0.06, steer 2 x at the 3 below: guidance.pace.window=[0.7,0.06]; guidance.pace.steer_window=[0.05,0]"
  - "edit to 0.03, steer 2 x at the last 2: guidance.pace.window=[0.7,0.03]; guidance.pace.steer_window=[0.02,0]"
  - "edit to 0.03, steer 1 x at the last 2: guidance.pace.window=[0.7,0.03]; guidance.pace.steer_window=[0.02,0]; guidance.pace.steer_iters=1"
  - "edit to 0.03, the last 2 steps the network's, no steering: guidance.pace.window=[0.7,0.03]; guidance.pace.steer_iters=0"
  - "edit to 0.01, steer 2 x at the last step (builtin.yaml): guidance.pace.window=[0.7,0.01]; guidance.pace.steer_window=[0.0,0]"
seeds: [0, 1, 2]
metrics: [avg_err_m, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, sample_s]
plot_axis: trajectory
