# Pace Controller replacement: root-only vs rigid whole-body translation, noised vs clean target,
# with and without the late x0 optimisation (opt_steps all vs window only), on the paper's schedule
# (guidance.preset: paper), with the built-in model and builtin.yaml's caption, leader 1 on a 5.5 m
# S-curve at 1.1 m/s. About 1 min on 2 cores:
#   lf ablate --config configs/ablate/replacement.yaml --out out/ablate/replacement
base: configs/generate/builtin.yaml
set:
  - guidance.preset=paper
  - trajectory=[configs/trajectories/walk/gentle/wide_s.csv]
grid:
  - "guidance.pace.mode = root | rigid"
  - "guidance.pace.noised_target = true | false"
  - "guidance.pace.opt_steps = all | window"
seeds: [0, 1]
metrics: [avg_err_m, loc_err_20cm, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, follower_foot_skating_ratio, penetration_ratio, sample_s]
