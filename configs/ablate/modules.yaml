# Paper Table 3: guidance modules on / off, with the sampling time per sample (sample_s), on the
# paper's schedule (guidance.preset: paper) and on the library's default (walk), with the built-in
# model and builtin.yaml's caption, leader 1 on a 5.5 m S-curve at 1.1 m/s. About 1 min on 2 cores:
#   lf ablate --config configs/ablate/modules.yaml --out out/ablate/modules
base: configs/generate/builtin.yaml
set:
  - trajectory=[configs/trajectories/walk/gentle/wide_s.csv]
variants:
  - "none: guidance.pace.enabled=false; guidance.adapter.enabled=false; guidance.feet.enabled=false"
  - "paper, pace only: guidance.preset=paper; guidance.adapter.enabled=false"
  - "paper, adapter only: guidance.preset=paper; guidance.pace.enabled=false"
  - "paper, pace + adapter: guidance.preset=paper"
  - "walk (the defaults):"
seeds: [0, 1, 2]
metrics: [avg_err_m, loc_err_20cm, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, follower_foot_skating_ratio, penetration_ratio, sample_s]
