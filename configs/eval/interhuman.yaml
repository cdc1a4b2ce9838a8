# lf eval: InterGen's evaluation protocol (spec §5.2) on the InterHuman test split with the released
# InterGen and InterCLIP checkpoints, for ground truth, text-only InterGen and Leader-Follower
# guidance (leader = person 1 on its ground-truth root path) — the paper's Table 1 setting, with the
# library's default guidance (guidance.preset: walk); --set generate.guidance.preset=paper runs the
# paper's own schedule.
# Weights and data are not in the repository: docs/evaluation.md says where to get and convert them.
generate:
  assets:
    checkpoint: weights/intergen.pt        # scripts/convert_intergen.py intergen.ckpt weights/intergen.pt
    vocab: ../shared/data/clip/bpe_simple_vocab_16e6.txt.gz
    mean: ../shared/data/stats/interhuman_262/global_mean.npy
    std: ../shared/data/stats/interhuman_262/global_std.npy
  diffusion:
    strategy: ddim50
    cfg_weight: 3.5
  guidance:
    pace:
      leader: "1"
  device: cuda
data:
  data_root: data/interhuman_processed
  split: test
evaluator_checkpoint: weights/interclip.pt  # scripts/convert_intergen.py --kind interclip interclip.ckpt weights/interclip.pt
protocol:
  methods: [ground_truth, text_only, guided]
  replications: 20
  batch_size: 96
