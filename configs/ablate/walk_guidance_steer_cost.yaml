# Steering at fewer steps (docs/notes/guidance-studies.md "Steering at a few steps"): leader 1 on the four walking
# paths at 0.6 m/s, x_t steered through the network (pace.steer_*, no x0 edit, adapter off) at a few
# steps of t/T <= 0.5 or 0.3 only, against the unguided sample and the defaults; seeds 0-2 (about
# 6 min on 2 cores; time it on an otherwise idle machine):
#   lf ablate --config configs/ablate/walk_guidance_steer_cost.yaml --out out/eval_builtin/walk_guidance_steer_cost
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
  # the floor term as this table was measured (at every step, 0.25; the default is 1 at the last step)
  - guidance.pace.floor_weight=0.25
  - guidance.pace.floor_max_step=100000
  - text=two people walk together, one leading the other.
  - length=150
  - guidance.pace.leader=1
grid:
  - "trajectory = [configs/trajectories/walk/slow/s_curve_0.6.csv] | [configs/trajectories/walk/slow/figure_eight_0.6.csv] | [configs/trajectories/walk/slow/spiral_0.6.csv] | [configs/trajectories/walk/slow/zigzag_0.6.csv]"
variants:
  - "no guidance: guidance.pace.enabled=false; guidance.adapter.enabled=false"
  - "guided (defaults):"
  - "steered, 2 x 1.0 at all 25 steps of t/T <= 0.5: guidance.pace.steer_iters=2; guidance.pace.opt_iters=0; guidance.pace.window=[0,0]; guidance.adapter.enabled=false"
  - "steered, 2 x 1.0 at 8 steps of t/T <= 0.5: guidance.pace.steer_iters=2; guidance.pace.steer_num_steps=8; guidance.pace.opt_iters=0; guidance.pace.window=[0,0]; guidance.adapter.enabled=false"
  - "steered, 2 x 1.0 at 4 steps of t/T <= 0.5: guidance.pace.steer_iters=2; guidance.pace.steer_num_steps=4; guidance.pace.opt_iters=0; guidance.pace.window=[0,0]; guidance.adapter.enabled=false"
  - "steered, 2 x 1.0 at 3 steps of t/T <= 0.3: guidance.pace.steer_iters=2; guidance.pace.steer_window=[0.3,0]; guidance.pace.steer_num_steps=3; guidance.pace.opt_iters=0; guidance.pace.window=[0,0]; guidance.adapter.enabled=false"
  - "steered, 1 x 1.0 at 6 steps of t/T <= 0.5: guidance.pace.steer_iters=1; guidance.pace.steer_num_steps=6; guidance.pace.opt_iters=0; guidance.pace.window=[0,0]; guidance.adapter.enabled=false"
seeds: [0, 1, 2]
metrics: [avg_err_m, leader_foot_skating_ratio, leader_foot_contact_ratio, leader_bone_length_std_m, penetration_ratio, sample_s]
plot_axis: trajectory
