# lf generate with the golden tiny InterGen sizes (random reference weights: the demo of today).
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
diffusion:
  strategy: ddim50
  cfg_weight: 3.5
text: Two people are dancing together.
length: 210
seed: 0
