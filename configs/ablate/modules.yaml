# Paper Table 3: guidance modules on / off, with the sampling time per sample (sample_s).
base: configs/generate/tiny.yaml
set:
  - guidance.adapter.num_steps=6   # the adapter as measured (6 runs x 30 iterations, lr 0.02; defaults until 2026-12-24)
  - guidance.adapter.iters=30
  - guidance.adapter.lr=0.02
  - assets.checkpoint=out/intergen-tiny.pt
  - trajectory=[configs/trajectories/circle_r1.csv]
  - length=120
variants:
  - "none: guidance.pace.enabled=false; guidance.adapter.enabled=false"
  - "pace only: guidance.adapter.enabled=false"
  - "adapter only: guidance.pace.enabled=false"
  - "pace + adapter:"
seeds: [0, 1, 2]
