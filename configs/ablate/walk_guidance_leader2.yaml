# The built-in model's guidance on walking-speed paths (docs/guidance.md "Walking paths"): leader 2,
# four paths of configs/trajectories/walk/ (scripts/make_walk_paths.py; the _left copies start 1.2 m to
# person 1's left, where person 2 stands) x 10 seeds, 150 frames, against the same samples without guidance:
#   lf ablate --config configs/ablate/walk_guidance_leader2.yaml --out out/ablate/walk_leader2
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
  - text=two people walk together, one leading the other.
  - length=150
  - guidance.pace.leader=2
grid:
  - "trajectory = [configs/trajectories/walk/s_curve_left.csv] | [configs/trajectories/walk/figure_eight_left.csv] | [configs/trajectories/walk/spiral_left.csv] | [configs/trajectories/walk/zigzag_left.csv]"
variants:
  - "no guidance: guidance.pace.enabled=false; guidance.adapter.enabled=false"
  - "guided (defaults):"
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
metrics: [avg_err_m, traj_err_20cm, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, leader_pelvis_height_m, leader_root_jitter_m, follower_foot_skating_ratio, follower_pelvis_height_m, penetration_ratio, sample_s]
plot_axis: trajectory
