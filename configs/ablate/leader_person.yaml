# Paper Table 2: the trajectory is given for person 1, person 2, or both, on the paper's schedule
# (guidance.preset: paper), with the built-in model and builtin.yaml's caption on a 5.5 m S-curve at
# 1.1 m/s (person 2's copy starts 1.2 m to +X, where person 2 stands). About 1 min on 2 cores:
#   lf ablate --config configs/ablate/leader_person.yaml --out out/ablate/leader_person
base: configs/generate/builtin.yaml
set:
  - guidance.preset=paper
variants:
  - "person 1: guidance.pace.leader=1; trajectory=[configs/trajectories/walk/gentle/wide_s.csv]"
  - "person 2: guidance.pace.leader=2; trajectory=[configs/trajectories/walk/gentle/wide_s_left.csv]"
  - "both: guidance.pace.leader=both; trajectory=[configs/trajectories/walk/gentle/wide_s.csv, configs/trajectories/walk/gentle/wide_s_left.csv]"
seeds: [0, 1, 2]
metrics: [avg_err_m, loc_err_20cm, leader_foot_skating_ratio, leader_bone_length_std_m, penetration_ratio, sample_s]
