# CPU-test sizes: those of the golden set ../shared/golden/intergen-tiny (config.yaml `model:`).
num_layers: 2
num_heads: 4
latent_dim: 64
ff_size: 128
input_dim: 262
dropout: 0.1
max_len: 5000
clip_width: 64
clip_layers: 2
clip_heads: 4
clip_vocab_size: 49408
clip_context_length: 77
text_enc_layers: 2
text_enc_heads: 4
text_enc_ff_size: 128
