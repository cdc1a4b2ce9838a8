# The foot-plant term (guidance.feet, docs/guidance.md "Planting the feet") on the built-in model:
# leader 1 on the four gentle walking paths x 10 seeds, builtin.yaml's guidance without and with the
# term (at the last step only, inside the Pace Controller's passes: no extra pass; and down from
# t/T = 0.1, with passes of its own before the last), and text only without and with it. The feet term's own
# steps take 2 passes each here (guidance.feet.iters=2; the term's own default is 4).
# About 15 min on 2 cores, shared with other jobs:
#   lf ablate --config configs/ablate/walk_feet_leader1.yaml --out out/eval_builtin/walk_feet_leader1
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
grid:
  - "trajectory = [configs/trajectories/walk/gentle/arc.csv] | [configs/trajectories/walk/gentle/wide_s.csv] | [configs/trajectories/walk/gentle/corner.csv] | [configs/trajectories/walk/gentle/lane_change.csv]"
variants:
  - "text only: guidance.pace.enabled=false; guidance.adapter.enabled=false; guidance.feet.enabled=false"
  - "text only, feet from 0.1: guidance.pace.enabled=false; guidance.adapter.enabled=false; guidance.feet.enabled=true; guidance.feet.window=[0.1,0]; guidance.feet.iters=2"
  - "builtin.yaml, no feet term: guidance.feet.enabled=false"
  - "feet at the last step: guidance.feet.enabled=true; guidance.feet.window=[0,0]"
  - "feet at 0.1 and the last: guidance.feet.enabled=true; guidance.feet.window=[0.1,0]; guidance.feet.num_steps=2; guidance.feet.iters=2"
  - "feet from 0.1: guidance.feet.enabled=true; guidance.feet.window=[0.1,0]; guidance.feet.iters=2"
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
metrics: [avg_err_m, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, follower_foot_skating_ratio, penetration_ratio, sample_s]
plot_axis: trajectory
