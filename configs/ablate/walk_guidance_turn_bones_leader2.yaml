# Candidate defaults from configs/ablate/walk_guidance_turn_bones.yaml (a skeleton term of weight 0.8
# with the turn cap at 0.35, 0.5 or 0.7 rad; docs/notes/guidance-studies.md "A stronger skeleton term") over 10 seeds, leader 2, the four full-size walking paths:
#   lf ablate --config configs/ablate/walk_guidance_turn_bones_leader2.yaml --out out/eval_builtin/walk_guidance_turn_bones_leader2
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
  # the turn term as this table was measured (on; off by default, walk_guidance_turn_jitter.yaml)
  - guidance.pace.turn_weight=1
  - guidance.pace.turn_max_step=0.35
  # the floor term as this table was measured (at every step, 0.25; the default is 1 at the last step)
  - guidance.pace.floor_weight=0.25
  - guidance.pace.floor_max_step=100000
  - text=two people walk together, one leading the other.
  - length=150
  - guidance.pace.leader=2
grid:
  - "trajectory = [configs/trajectories/walk/s_curve_left.csv] | [configs/trajectories/walk/figure_eight_left.csv] | [configs/trajectories/walk/spiral_left.csv] | [configs/trajectories/walk/zigzag_left.csv]"
variants:
  - "cap 0.35, bones 0.8 (the paper preset's): guidance.pace.turn_max_step=0.35; guidance.pace.bone_weight=0.8"
  - "cap 0.7, bones 0.8: guidance.pace.turn_max_step=0.7; guidance.pace.bone_weight=0.8"
  - "cap 0.5, bones 0.8: guidance.pace.turn_max_step=0.5; guidance.pace.bone_weight=0.8"
  - "cap 0.7, bones 0.7: guidance.pace.turn_max_step=0.7; guidance.pace.bone_weight=0.7"
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
metrics: [avg_err_m, traj_err_20cm, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, follower_foot_skating_ratio, penetration_ratio, sample_s]
plot_axis: trajectory
