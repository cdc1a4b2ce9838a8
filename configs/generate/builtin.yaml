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
text: two people walk together, one leading the other.
length: 150
# Beyond 150 frames (the clips it was trained on are at most 160): windows of 150, 30 shared.
long_take:
  window: 150
  overlap: 30
seed: 0
