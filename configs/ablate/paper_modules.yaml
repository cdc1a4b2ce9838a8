# Paper Table 3 with the full protocol: Pace Controller / adapter on and off, with the time per sample.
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
variants:
  - "none: generate.guidance.pace.enabled=false; generate.guidance.adapter.enabled=false"
  - "pace: generate.guidance.adapter.enabled=false"
  - "adapter: generate.guidance.pace.enabled=false"
  - "pace + adapter:"
metrics: [fid, r_precision_top1, mm_dist, avg_err_m, loc_err_20cm, penetration_ratio, max_penetration_m, sample_s]
