# Paper Table 3: guidance modules on / off, with the sampling time per sample (sample_s).
base: configs/generate/tiny.yaml
set:
  - assets.checkpoint=out/intergen-tiny.pt
  - trajectory=[configs/trajectories/circle_r1.csv]
  - length=120
variants:
  - "none: guidance.pace.enabled=false; guidance.adapter.enabled=false"
  - "pace only: guidance.adapter.enabled=false"
  - "adapter only: guidance.pace.enabled=false"
  - "pace + adapter:"
seeds: [0, 1, 2]
