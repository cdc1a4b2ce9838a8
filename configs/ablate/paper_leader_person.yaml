# Paper Table 2 with the full protocol: the ground-truth trajectory given to person 1, person 2 or both.
kind: eval
method: guided
base: configs/eval/interhuman.yaml
set:
  - generate.guidance.preset=paper   # the paper's schedule: these are the paper's tables
  - generate.guidance.adapter.num_steps=6   # the adapter as measured (6 runs x 30 iterations, lr 0.02; the defaults are 2 x 15, lr 0.04)
  - generate.guidance.adapter.iters=30
  - generate.guidance.adapter.lr=0.02
  - protocol.methods=[guided]
  - protocol.replications=5
grid:
  - "generate.guidance.pace.leader = 1 | 2 | both"
metrics: [fid, r_precision_top1, r_precision_top3, mm_dist, diversity, avg_err_m, loc_err_20cm, penetration_ratio]
