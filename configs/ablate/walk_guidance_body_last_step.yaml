# How much of the skeleton term's effect is its last-step edit (docs/guidance.md "A stronger skeleton
# term"): the defaults against the same with the last step left to the network (body_min_step 1:
# the skeleton and floor terms skip k = 0), leader 1, the four full-size walking paths, seeds 0-9:
#   lf ablate --config configs/ablate/walk_guidance_body_last_step.yaml --out out/eval_builtin/walk_guidance_body_last_step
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
  - "last step the network's: guidance.pace.body_min_step=1"
  - "skeleton 0.5, last step the network's: guidance.pace.body_min_step=1; guidance.pace.bone_weight=0.5"
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
metrics: [avg_err_m, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, penetration_ratio, sample_s]
plot_axis: trajectory
