# Paper Fig. 6: the Pace Controller's replacement window [T1, T2] (fractions of the denoising
# horizon), on the demo generation. Paths are relative to the repository root.
base: configs/generate/tiny.yaml
set:
  - guidance.adapter.num_steps=6   # the adapter as measured (6 runs x 30 iterations, lr 0.02; defaults until 2026-12-24)
  - guidance.adapter.iters=30
  - guidance.adapter.lr=0.02
  - assets.checkpoint=out/intergen-tiny.pt
  - trajectory=[configs/trajectories/circle_r1.csv]
  - length=120
grid:
  - "guidance.pace.window = [0.9, 0.1] | [0.8, 0.2] | [0.7, 0.3] | [0.6, 0.4] | [0.5, 0.5]"
seeds: [0, 1, 2]
