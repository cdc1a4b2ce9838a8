# The adapter under builtin.yaml's steered guidance where the pair can collide (docs/guidance.md
# "Steering the leader's walk"): leader 2 on the four gentle paths as written, i.e. starting where
# person 1 stands, x 10 seeds; adapter off, on (its x0 edit, the default) and steering the follower
# instead (adapter.edit false, adapter.steer_weight 1: its hinges in the steering loss). About 4 min:
#   lf ablate --config configs/ablate/walk_steered_collision.yaml --out out/eval_builtin/walk_steered_collision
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
  - "trajectory = [configs/trajectories/walk/gentle/arc.csv] | [configs/trajectories/walk/gentle/wide_s.csv] | [configs/trajectories/walk/gentle/corner.csv] | [configs/trajectories/walk/gentle/lane_change.csv]"
variants:
  - "adapter off: guidance.adapter.enabled=false"
  - "adapter on (builtin.yaml):"
  - "follower steered, no edit: guidance.adapter.edit=false; guidance.adapter.steer_weight=1"
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
metrics: [avg_err_m, leader_foot_skating_ratio, follower_foot_skating_ratio, follower_foot_contact_ratio, follower_bone_length_std_m, penetration_frames, penetration_ratio, max_penetration_m, sample_s]
plot_axis: trajectory
