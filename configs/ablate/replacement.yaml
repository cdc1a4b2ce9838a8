# Pace Controller replacement: root-only vs rigid whole-body translation, noised vs clean target,
# with and without the late x0 optimisation (opt_steps all vs window only).
base: configs/generate/tiny.yaml
set:
  - guidance.adapter.num_steps=6   # the adapter as measured (6 runs x 30 iterations, lr 0.02; defaults until 2026-12-24)
  - guidance.adapter.iters=30
  - guidance.adapter.lr=0.02
  - assets.checkpoint=out/intergen-tiny.pt
  - trajectory=[configs/trajectories/circle_r1.csv]
  - length=120
grid:
  - "guidance.pace.mode = root | rigid"
  - "guidance.pace.noised_target = true | false"
  - "guidance.pace.opt_steps = all | window"
seeds: [0, 1]
