# The built-in model's guidance on the walking paths at higher classifier-free guidance weights
# (docs/notes/guidance-studies.md "The guidance weight"): text only, the model walks faster at a higher
# CFG weight (held out: 0.98 m/s at 3.5, 1.91 m/s at 6); leader 1, the four walking paths x 5 seeds.
#   lf ablate --config configs/ablate/walk_guidance_cfg.yaml --out out/ablate/walk_cfg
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
  - guidance.pace.leader=1
grid:
  - "trajectory = [configs/trajectories/walk/s_curve.csv] | [configs/trajectories/walk/figure_eight.csv] | [configs/trajectories/walk/spiral.csv] | [configs/trajectories/walk/zigzag.csv]"
variants:
  - "no guidance, CFG 3.5: guidance.pace.enabled=false; guidance.adapter.enabled=false"
  - "guided, CFG 3.5 (defaults):"
  - "no guidance, CFG 5: diffusion.cfg_weight=5; guidance.pace.enabled=false; guidance.adapter.enabled=false"
  - "guided, CFG 5: diffusion.cfg_weight=5"
  - "no guidance, CFG 6: diffusion.cfg_weight=6; guidance.pace.enabled=false; guidance.adapter.enabled=false"
  - "guided, CFG 6: diffusion.cfg_weight=6"
seeds: [0, 1, 2, 3, 4]
metrics: [avg_err_m, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, leader_pelvis_height_m, leader_root_jitter_m, follower_foot_skating_ratio, penetration_ratio, sample_s]
plot_axis: trajectory
