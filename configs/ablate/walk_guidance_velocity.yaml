# The velocity channels of the carried edit (docs/notes/guidance-studies.md "Velocities on the last step"): leader 1
# on the four walking paths x 10 seeds, the Pace Controller's edit written into the velocity channels at
# every step against on the returned x0 only, with the leader's posture, root jitter and bones beside
# the skating:
#   lf ablate --config configs/ablate/walk_guidance_velocity.yaml --out out/ablate/walk_velocity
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
  - text=two people walk together, one leading the other.
  - length=150
  - guidance.pace.leader=1
  - guidance.pace.turn_weight=0
grid:
  - "trajectory = [configs/trajectories/walk/s_curve.csv] | [configs/trajectories/walk/figure_eight.csv] | [configs/trajectories/walk/spiral.csv] | [configs/trajectories/walk/zigzag.csv]"
variants:
  - "velocities at every step: guidance.pace.edit_velocity=every"
  - "velocities on the returned x0: guidance.pace.edit_velocity=final"
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
metrics: [avg_err_m, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, leader_pelvis_height_m, leader_root_jitter_m, follower_foot_skating_ratio, penetration_frames]
plot_axis: trajectory
