# lf generate with the built-in model (models/lf-tiny-cmu.pt, models/README.md): the tiny
# InterGen sizes of configs/train/builtin.yaml. The archive carries its own word vocabulary and
# normalisation statistics, so assets.vocab / mean / std are not read and nothing from ../shared
# is needed:
#   lf generate --config configs/generate/builtin.yaml --trajectory configs/trajectories/circle_r1.csv --out out/demo
model:
  num_layers: 2
  num_heads: 4
  latent_dim: 64
  ff_size: 128
  clip_width: 64
  clip_layers: 2
  clip_heads: 4
  text_enc_layers: 2
  text_enc_heads: 4
  text_enc_ff_size: 128
  clip_vocab_size: 128
assets:
  checkpoint: models/lf-tiny-cmu.pt
diffusion:
  strategy: ddim50
  cfg_weight: 3.5
text: two people walk towards each other, shake hands and walk apart
length: 150
seed: 0
