# What the adapter's optimiser needs (issue 15 §3: its 6 runs x 30 iterations are most of the guided
# sample's cost at batch 1 on the GPU): fewer iterations with the same reach (iters x lr), fewer runs,
# on the two paths where the pair collides without it (leader 2 starting where person 1 stands) x 10 seeds:
#   lf ablate --config configs/ablate/walk_guidance_adapter_cost.yaml --out out/ablate/walk_adapter_cost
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
  - guidance.pace.leader=2
grid:
  - "trajectory = [configs/trajectories/walk/s_curve.csv] | [configs/trajectories/walk/zigzag.csv]"
variants:
  - "adapter off: guidance.adapter.enabled=false"
  - "6 runs x 30 iterations, lr 0.02 (the adapter as it was measured first): guidance.adapter.num_steps=6; guidance.adapter.iters=30; guidance.adapter.lr=0.02"
  - "6 runs x 10, lr 0.06: guidance.adapter.num_steps=6; guidance.adapter.iters=10; guidance.adapter.lr=0.06"
  - "6 runs x 5, lr 0.12: guidance.adapter.num_steps=6; guidance.adapter.iters=5; guidance.adapter.lr=0.12"
  - "3 runs x 30, lr 0.02: guidance.adapter.num_steps=3; guidance.adapter.iters=30; guidance.adapter.lr=0.02"
  - "3 runs x 10, lr 0.06: guidance.adapter.num_steps=3; guidance.adapter.iters=10; guidance.adapter.lr=0.06"
  - "6 runs, push only (0 iterations): guidance.adapter.num_steps=6; guidance.adapter.iters=0; guidance.adapter.lr=0.02"
  - "3 runs x 20, lr 0.03: guidance.adapter.num_steps=3; guidance.adapter.iters=20; guidance.adapter.lr=0.03"
  - "3 runs x 15, lr 0.04: guidance.adapter.num_steps=3; guidance.adapter.iters=15; guidance.adapter.lr=0.04"
  - "3 runs x 15, lr 0.02: guidance.adapter.num_steps=3; guidance.adapter.iters=15; guidance.adapter.lr=0.02"
  - "2 runs x 30, lr 0.02: guidance.adapter.num_steps=2; guidance.adapter.iters=30; guidance.adapter.lr=0.02"
  - "2 runs x 15, lr 0.04 (the defaults since): guidance.adapter.num_steps=2; guidance.adapter.iters=15; guidance.adapter.lr=0.04"
  - "2 runs x 20, lr 0.03: guidance.adapter.num_steps=2; guidance.adapter.iters=20; guidance.adapter.lr=0.03"
  - "1 run x 30, lr 0.02: guidance.adapter.num_steps=1; guidance.adapter.iters=30; guidance.adapter.lr=0.02"
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]
metrics: [avg_err_m, leader_foot_skating_ratio, follower_foot_skating_ratio, follower_bone_length_std_m, follower_root_jitter_m, penetration_frames, max_penetration_m, sample_s]
plot_axis: trajectory
