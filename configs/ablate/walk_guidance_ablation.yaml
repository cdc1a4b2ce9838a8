# What each part of the guidance does (docs/notes/guidance-studies.md "Ablation"): leader 1 on the four walking
# paths x 3 seeds, the built-in model, 150 frames:
#   lf ablate --config configs/ablate/walk_guidance_ablation.yaml --out out/ablate/walk_ablation
# projection = lf's earlier defaults (x0 stamped onto the path at every step, edit not carried);
# window only = the paper read literally (root replacement and x0 optimisation only in the window);
# then the defaults with one part changed at a time.
# Pinned to the defaults these rows were measured with (turn cap 0.35 rad, skeleton weight 0.5; the
# paper preset's skeleton weight is 0.8, configs/ablate/walk_guidance_turn_bones_leader1.yaml).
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
  # the floor term as this table was measured (at every step, 0.25; the default is 1 at the last step)
  - guidance.pace.floor_weight=0.25
  - guidance.pace.floor_max_step=100000
  - guidance.pace.turn_max_step=0.35
  - guidance.pace.bone_weight=0.5
  - text=two people walk together, one leading the other.
  - length=150
grid:
  - "trajectory = [configs/trajectories/walk/s_curve.csv] | [configs/trajectories/walk/figure_eight.csv] | [configs/trajectories/walk/spiral.csv] | [configs/trajectories/walk/zigzag.csv]"
variants:
  - "projection (earlier defaults): guidance.pace.turn_weight=0; guidance.pace.bone_weight=0; guidance.pace.floor_weight=0; guidance.pace.carry_edit=false; guidance.pace.smooth_sigma=0; guidance.pace.edit_velocity=final; guidance.pace.noise=fresh; guidance.adapter.frames=colliding; guidance.adapter.carry_edit=false; guidance.adapter.window=[0.7, 0.3]; guidance.adapter.num_steps=3; guidance.adapter.velocity_margin=-1"
  - "window only (paper-literal): guidance.pace.turn_weight=0; guidance.pace.bone_weight=0; guidance.pace.floor_weight=0; guidance.pace.opt_steps=window; guidance.pace.mode=root; guidance.pace.carry_edit=false; guidance.pace.smooth_sigma=0; guidance.pace.edit_velocity=final"
  - "defaults, edit not carried: guidance.pace.carry_edit=false; guidance.adapter.carry_edit=false"
  - "defaults, root mode: guidance.pace.mode=root"
  - "defaults, no smoothing: guidance.pace.smooth_sigma=0"
  - "defaults, velocities on the last step only: guidance.pace.edit_velocity=final"
  - "defaults, half strength after the window: guidance.pace.late_scale=0.5"
  - "defaults, no floor term: guidance.pace.floor_weight=0"
  - "defaults, no skeleton term: guidance.pace.bone_weight=0"
  - "defaults, no body terms (floats): guidance.pace.floor_weight=0; guidance.pace.bone_weight=0"
  - "defaults, body terms not at the last step: guidance.pace.body_min_step=1"
  - "defaults, floor term 0.5: guidance.pace.floor_weight=0.5"
  - "defaults, adapter off: guidance.adapter.enabled=false"
  - "defaults, no turn term: guidance.pace.turn_weight=0"
  - "defaults:"
seeds: [0, 1, 2]
metrics: [avg_err_m, traj_err_20cm, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, follower_foot_skating_ratio, penetration_ratio, sample_s]
plot_axis: trajectory
