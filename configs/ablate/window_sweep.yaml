# Paper Fig. 6: the Pace Controller's replacement window [T1, T2] (fractions of the denoising
# horizon), on the paper's schedule (guidance.preset: paper), with the built-in model (it ships in the
# repository: nothing to download) and builtin.yaml's caption, leader 1 on a 5.5 m S-curve at 1.1 m/s.
# Paths are relative to the repository root. About 1 min on 2 cores:
#   lf ablate --config configs/ablate/window_sweep.yaml --out out/ablate/window_sweep
base: configs/generate/builtin.yaml
set:
  - guidance.preset=paper
  - trajectory=[configs/trajectories/walk/gentle/wide_s.csv]
grid:
  - "guidance.pace.window = [0.9, 0.1] | [0.8, 0.2] | [0.7, 0.3] | [0.6, 0.4] | [0.5, 0.5]"
seeds: [0, 1, 2]
metrics: [avg_err_m, loc_err_20cm, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, follower_foot_skating_ratio, penetration_ratio, sample_s]
