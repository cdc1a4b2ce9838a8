# The foot-plant term's weight inside the Pace Controller's passes (guidance.feet.pace_weight;
# docs/guidance.md "Planting the feet, and a text-only pair kept apart"): leader 1 on the two gentle
# paths where the term costs the most path error, x 10 seeds, builtin.yaml's guidance with the term at
# the last step. About 5 min on 2 cores:
#   lf ablate --config configs/ablate/walk_feet_weight.yaml --out out/eval_builtin/walk_feet_weight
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
  - guidance.feet.enabled=true
grid:
  - "trajectory = [configs/trajectories/walk/gentle/arc.csv] | [configs/trajectories/walk/gentle/wide_s.csv]"
variants:
  - "weight 10: guidance.feet.pace_weight=10"
  - "weight 30: guidance.feet.pace_weight=30"
  - "weight 100 (default): guidance.feet.pace_weight=100"
  - "weight 300: guidance.feet.pace_weight=300"
  - "weight 100, 3 passes: guidance.pace.steer_iters=3"
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
metrics: [avg_err_m, leader_foot_skating_ratio, leader_bone_length_std_m, follower_foot_skating_ratio, penetration_ratio, sample_s]
plot_axis: trajectory
