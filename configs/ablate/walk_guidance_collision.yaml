# The adapter where the pair collides (docs/guidance.md "Adapter"): leader 2 on the four walking
# paths as written, i.e. starting where person 1 stands, x 10 seeds; adapter on vs off:
#   lf ablate --config configs/ablate/walk_guidance_collision.yaml --out out/ablate/walk_collision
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
  - "trajectory = [configs/trajectories/walk/s_curve.csv] | [configs/trajectories/walk/figure_eight.csv] | [configs/trajectories/walk/spiral.csv] | [configs/trajectories/walk/zigzag.csv]"
variants:
  - "adapter off: guidance.adapter.enabled=false"
  - "adapter on (defaults):"
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
metrics: [avg_err_m, leader_foot_skating_ratio, leader_foot_contact_ratio, follower_foot_skating_ratio, follower_foot_contact_ratio, follower_bone_length_std_m, penetration_frames, penetration_ratio, max_penetration_m, sample_s]
plot_axis: trajectory
