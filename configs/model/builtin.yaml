# The built-in model's sizes (models/lf-mocap.pt; the model group of configs/generate/builtin.yaml),
# for lf_bench --model configs/model/builtin.yaml --checkpoint models/lf-mocap.pt.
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
