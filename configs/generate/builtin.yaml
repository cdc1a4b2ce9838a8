# lf generate with the built-in model (models/lf-mocap.pt, models/README.md): an InterGen of the
# sizes below trained by lf train (configs/train/builtin.yaml) on lf's real-data training set
# (Bandai-Namco pairs, SBU Kinect interactions, CMU; lf dataset). The archive carries its own word
# vocabulary and normalisation statistics, so assets.vocab / mean / std are not read and nothing
# from ../shared is needed:
#   lf generate --config configs/generate/builtin.yaml --trajectory configs/trajectories/walk/s_curve.csv --out out/demo
model:
  num_layers: 3
  num_heads: 4
  latent_dim: 128
  ff_size: 256
  max_len: 1000
  clip_width: 128
  clip_layers: 2
  clip_heads: 4
  text_enc_layers: 2
  text_enc_heads: 4
  text_enc_ff_size: 256
  clip_vocab_size: 512
assets:
  checkpoint: models/lf-mocap.pt
diffusion:
  strategy: ddim50
  cfg_weight: 3.5
# A caption in the words of its training set (Bandai-Namco's "walk forward" clips in an
# "energetic" style): with it this model walks at 0.9-1.2 m/s and lifts its feet; with
# "two people walk together, one leading the other." it shuffles at 0.4-0.6 m/s, and a leader
# steered along a walking-speed path slides (docs/notes/guidance-studies.md "Steering the leader's walk").
text: one person walks forward energetically ahead and the other follows behind.
length: 150
# Beyond 150 frames (the clips it was trained on are at most 160): windows of 150, 30 shared.
long_take:
  window: 150
  overlap: 30
seed: 0
# Guidance: the library's defaults (guidance.preset: walk, docs/guidance.md "Presets"): the Pace
# Controller's x0 edit from t/T = 0.7 down to the step before the last, the last step the network's
# own at an x_t steered onto the path (2 gradient steps through the network), and the follower's
# planted feet held at 3 steps of t/T <= 0.2. `--set guidance.preset=paper` runs the paper's
# schedule (an x0 edit at every step: the leader meets the path to 1-2 cm and slides).
