# Both people on walking paths (docs/guidance.md "Both people on walking paths"): the built-in model,
# leader 2, the four gentle paths of configs/trajectories/walk/gentle/ (tuned on) and the two of
# configs/trajectories/walk/heldout/ (made for this table, tuned on by nothing), x 10 seeds; the
# library's defaults (guidance.preset: walk) with builtin.yaml's own caption, a plain caption in the
# model's vocabulary and one with words it does not know (lf generate warns about them), and the
# paper's schedule (guidance.preset: paper) with the own caption. About 10 min on 2 cores:
#   lf ablate --config configs/ablate/walk_both_leader2.yaml --out out/eval_builtin/walk_both_leader2
kind: generate
base: configs/generate/builtin.yaml
set:
  - guidance.pace.leader=2
grid:
  - "trajectory = [configs/trajectories/walk/gentle/arc_left.csv] | [configs/trajectories/walk/gentle/wide_s_left.csv] | [configs/trajectories/walk/gentle/corner_left.csv] | [configs/trajectories/walk/gentle/lane_change_left.csv] | [configs/trajectories/walk/heldout/bend_left_left.csv] | [configs/trajectories/walk/heldout/diagonal_weave_left.csv]"
variants:
  - "walk, own caption:"
  - "walk, plain caption: text=two people walk together, one leading the other."
  - "walk, unknown words: text=one person strides briskly ahead and the other trails behind."
  - "paper, own caption: guidance.preset=paper"
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
metrics: [avg_err_m, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, follower_foot_skating_ratio, follower_foot_contact_ratio, follower_bone_length_std_m, follower_speed_ratio, pair_distance_min_m, pair_distance_max_m, penetration_frames, sample_s]
plot_axis: trajectory
