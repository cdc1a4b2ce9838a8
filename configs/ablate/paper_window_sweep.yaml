# Paper Fig. 6 with the full protocol: FID / R-precision / trajectory error of the guided method
# against the Pace Controller's window. Needs the released weights and InterHuman (configs/eval/interhuman.yaml).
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
  - "generate.guidance.pace.window = [0.9, 0.1] | [0.8, 0.2] | [0.7, 0.3] | [0.6, 0.4] | [0.5, 0.5]"
metrics: [fid, r_precision_top1, r_precision_top3, mm_dist, avg_err_m, loc_err_20cm, penetration_ratio]
