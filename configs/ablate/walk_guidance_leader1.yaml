# Guidance that keeps the motion human (docs/guidance.md "Walking paths"): leader 1 on four
# walking-speed paths (configs/trajectories/walk/, scripts/make_walk_paths.py) x 10 seeds, the built-in model, 150 frames:
#   lf ablate --config configs/ablate/walk_guidance_leader1.yaml --out out/ablate/walk_leader1
# Variants: no guidance (the same sampling as text only, measured against the path), the earlier
# defaults (an exact projection of x0 at every step), the paper-literal window-only controller,
# and the carried, smoothed x0 edit with and without the adapter.
kind: generate
base: configs/generate/builtin.yaml
set:
  - text=two people walk together, one leading the other.
  - length=150
  - guidance.pace.leader=1
grid:
  - "trajectory = [configs/trajectories/walk/s_curve.csv] | [configs/trajectories/walk/figure_eight.csv] | [configs/trajectories/walk/spiral.csv] | [configs/trajectories/walk/zigzag.csv]"
variants:
  - "no guidance: guidance.pace.enabled=false; guidance.adapter.enabled=false"
  - "projection (earlier defaults): guidance.pace.carry_edit=false; guidance.pace.smooth_sigma=0; guidance.pace.late_scale=1; guidance.pace.edit_velocity=final; guidance.pace.noise=fresh; guidance.adapter.frames=colliding; guidance.adapter.carry_edit=false; guidance.adapter.window=[0.7, 0.3]; guidance.adapter.num_steps=3"
  - "window only (paper-literal): guidance.pace.opt_steps=window; guidance.pace.mode=root; guidance.pace.carry_edit=false; guidance.pace.smooth_sigma=0; guidance.adapter.enabled=false"
  - "carried x0 edit, no adapter: guidance.adapter.enabled=false"
  - "carried x0 edit, root only: guidance.pace.mode=root; guidance.adapter.enabled=false"
  - "carried x0 edit + adapter:"
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
metrics: [avg_err_m, traj_err_20cm, leader_foot_skating_ratio, leader_bone_length_std_m, follower_foot_skating_ratio, penetration_ratio, sample_s]
plot_axis: trajectory
