# A larger turn cap with a stronger skeleton term (docs/guidance.md "Turning the body to face along
# the path"): the 0.7 rad cap slid less but tore the skeleton (1.7 cm bone std on the spiral); does a
# skeleton term of weight 0.8-1 keep the bones whole at that cap? Leader 1, the four full-size
# walking paths (1.3-1.7 m/s), seeds 0-2:
#   lf ablate --config configs/ablate/walk_guidance_turn_bones.yaml --out out/eval_builtin/walk_guidance_turn_bones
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
  - guidance.adapter.num_steps=6   # the adapter as measured (6 runs x 30 iterations, lr 0.02; the defaults are 2 x 15, lr 0.04)
  - guidance.adapter.iters=30
  - guidance.adapter.lr=0.02
  # the turn term as this table was measured (on; off by default, walk_guidance_turn_jitter.yaml)
  - guidance.pace.turn_weight=1
  - guidance.pace.turn_max_step=0.35
  # the floor term as this table was measured (at every step, 0.25; the default is 1 at the last step)
  - guidance.pace.floor_weight=0.25
  - guidance.pace.floor_max_step=100000
  - text=two people walk together, one leading the other.
  - length=150
  - guidance.pace.leader=1
grid:
  - "trajectory = [configs/trajectories/walk/s_curve.csv] | [configs/trajectories/walk/figure_eight.csv] | [configs/trajectories/walk/spiral.csv] | [configs/trajectories/walk/zigzag.csv]"
variants:
  - "cap 0.35, bones 0.5 (the defaults then): guidance.pace.turn_max_step=0.35; guidance.pace.bone_weight=0.5"
  - "cap 0.7: guidance.pace.turn_max_step=0.7"
  - "cap 0.7, bones 0.8: guidance.pace.turn_max_step=0.7; guidance.pace.bone_weight=0.8"
  - "cap 0.7, bones 1.0: guidance.pace.turn_max_step=0.7; guidance.pace.bone_weight=1.0"
  - "cap 1.0, bones 1.0: guidance.pace.turn_max_step=1.0; guidance.pace.bone_weight=1.0"
  - "bones 1.0: guidance.pace.turn_max_step=0.35; guidance.pace.bone_weight=1.0"
seeds: [0, 1, 2]
metrics: [avg_err_m, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, follower_foot_skating_ratio, penetration_ratio, sample_s]
plot_axis: trajectory
