# Paper Table 2: the trajectory is given for person 1, person 2, or both.
base: configs/generate/tiny.yaml
set:
  - guidance.adapter.num_steps=6   # the adapter as measured (6 runs x 30 iterations, lr 0.02; defaults until 2026-12-24)
  - guidance.adapter.iters=30
  - guidance.adapter.lr=0.02
  - assets.checkpoint=out/intergen-tiny.pt
  - length=120
variants:
  - "person 1: guidance.pace.leader=1; trajectory=[configs/trajectories/circle_r1.csv]"
  - "person 2: guidance.pace.leader=2; trajectory=[configs/trajectories/circle_r1.csv]"
  - "both: guidance.pace.leader=both; trajectory=[configs/trajectories/circle_r1.csv, configs/trajectories/l_path.json]"
seeds: [0, 1, 2]
