#include "lf/model/denoiser.h"

#include <cmath>

#include "lf/core/error.h"
#include "lf/kernels/fused_ops.h"

namespace lf::model {
namespace {
constexpr double kPeBase = 10000.0;
constexpr double kMaskValid = 0.5;  ///< mask > 0.5 = valid frame (upstream ~(mask > 0.5))
}  // namespace

PositionalEncodingImpl::PositionalEncodingImpl(int64_t d_model, int64_t max_len) {
  LF_CHECK(d_model > 0 && d_model % 2 == 0, "PositionalEncoding: d_model {} must be even", d_model);
  LF_CHECK(max_len > 0, "PositionalEncoding: max_len {} must be positive", max_len);
  auto table = torch::zeros({max_len, d_model});                                    // (max_len, d)
  auto position = torch::arange(0, max_len, torch::kFloat).unsqueeze(1);            // (max_len, 1)
  auto div_term = torch::exp(torch::arange(0, d_model, 2, torch::kFloat) * (-std::log(kPeBase) / d_model));
  using torch::indexing::Slice;
  table.index_put_({Slice(), Slice(0, torch::indexing::None, 2)}, torch::sin(position * div_term));
  table.index_put_({Slice(), Slice(1, torch::indexing::None, 2)}, torch::cos(position * div_term));
  pe = register_buffer("pe", table);
}

torch::Tensor PositionalEncodingImpl::forward(const torch::Tensor& x) {
  const int64_t T = x.size(1);
  LF_CHECK(T <= pe.size(0), "PositionalEncoding: {} frames exceed the table length max_len {}", T, pe.size(0));
  return x + pe.narrow(0, 0, T);  // (N, T, d) + (T, d)
}

TimestepEmbedderImpl::TimestepEmbedderImpl(int64_t latent_dim, PositionalEncoding shared_pe) {
  sequence_pos_encoder = register_module("sequence_pos_encoder", std::move(shared_pe));
  time_embed = register_module("time_embed",
                               torch::nn::Sequential(torch::nn::Linear(latent_dim, latent_dim), torch::nn::SiLU(),
                                                     torch::nn::Linear(latent_dim, latent_dim)));
}

torch::Tensor TimestepEmbedderImpl::forward(const torch::Tensor& t) {
  const auto& table = sequence_pos_encoder->pe;                              // (max_len, d)
  return time_embed->forward(table.index_select(0, t.to(table.device())));  // (B, d)
}

FinalLayerImpl::FinalLayerImpl(int64_t latent_dim, int64_t out_dim) {
  linear = register_module("linear", torch::nn::Linear(latent_dim, out_dim));
  zero_parameters(*linear);
}

InterDenoiserImpl::InterDenoiserImpl(const DenoiserOptions& o) : options(o) {
  sequence_pos_encoder = register_module("sequence_pos_encoder", PositionalEncoding(o.latent_dim(), o.max_len()));
  embed_timestep = register_module("embed_timestep", TimestepEmbedder(o.latent_dim(), sequence_pos_encoder));
  motion_embed = register_module("motion_embed", torch::nn::Linear(o.input_feats(), o.latent_dim()));
  text_embed = register_module("text_embed", torch::nn::Linear(o.text_emb_dim(), o.latent_dim()));
  blocks = register_module("blocks", torch::nn::ModuleList());
  const auto bo = BlockOptions(o.latent_dim(), o.num_heads(), o.ff_size()).dropout(o.dropout());
  for (int64_t i = 0; i < o.num_layers(); ++i) blocks->push_back(TransformerBlock(bo));
  out = register_module("out", FinalLayer(o.latent_dim(), o.input_feats()));
}

torch::Tensor InterDenoiserImpl::forward(const torch::Tensor& x, const torch::Tensor& t, const torch::Tensor& cond,
                                         const torch::Tensor& mask) {
  const int64_t F = options.input_feats();
  LF_CHECK(x.dim() == 3 && x.size(2) == 2 * F, "InterDenoiser: x must be (B, T, {}), got {}", 2 * F,
           lf::detail::shape_str(x.sizes().vec()));
  const int64_t B = x.size(0), T = x.size(1);
  LF_CHECK(t.dim() == 1 && t.size(0) == B && t.scalar_type() == torch::kLong,
           "InterDenoiser: t must be ({},) int64 timesteps, got {} {}", B, lf::detail::shape_str(t.sizes().vec()),
           c10::toString(t.scalar_type()));
  LF_CHECK(cond.defined(), "InterDenoiser: cond is undefined (pass zeros for the unconditional branch)");
  LF_CHECK_SHAPE(cond, {B, options.text_emb_dim()}, "InterDenoiser cond");
  // Checked where it costs nothing: a CUDA tensor would need a device-to-host read (a full
  // synchronisation) in every call; the sampler's timesteps come from a schedule that
  // lf::experiment::InterGenPipeline::sample checks against max_len once.
  if (B > 0 && t.device().is_cpu()) {
    const int64_t t_min = t.min().item<int64_t>(), t_max = t.max().item<int64_t>();
    LF_CHECK(t_min >= 0 && t_max < options.max_len(), "InterDenoiser: timesteps must be in [0, {}), got [{}, {}]",
             options.max_len(), t_min, t_max);
  }

  auto emb = embed_timestep(t) + text_embed(cond);                           // (B, E)
  auto persons = torch::cat({x.narrow(-1, 0, F), x.narrow(-1, F, F)}, 0);    // (2B, T, F): [a; b]
  auto h = sequence_pos_encoder(motion_embed(persons));                      // (2B, T, E)

  torch::Tensor kpm;  // (2B, T) bool, true = padding; undefined = none
  if (mask.defined()) {
    LF_CHECK_SHAPE(mask, {B, T}, "InterDenoiser mask (1 = valid frame)");
    auto pad = torch::logical_not(mask > kMaskValid);  // (B, T)
    kpm = torch::cat({pad, pad}, 0);
  }
  h = forward_blocks(h, emb, kpm);                                           // (2B, T, E)
  auto y = out(h);                                                           // (2B, T, F)
  return torch::cat({y.narrow(0, 0, B), y.narrow(0, B, B)}, -1);             // (B, T, 2F)
}

torch::Tensor InterDenoiserImpl::forward_blocks(const torch::Tensor& h, const torch::Tensor& emb,
                                                const torch::Tensor& key_padding_mask) {
  bool fused = !blocks->is_empty();
  for (const auto& module : *blocks) fused = fused && module->as<TransformerBlockImpl>()->fused_pair_applies(h);
  auto x = h;  // (2B, T, D)
  if (!fused) {
    // Each block attends person a to b and b to a: forward(h, other = [b; a]), without the copy.
    for (const auto& module : *blocks) x = module->as<TransformerBlockImpl>()->forward_pair(x, emb, key_padding_mask);
    return x;
  }
  const auto products = adaln_products(emb);  // (B, L * 8D)
  const int64_t width = 2 * options.latent_dim();
  torch::Tensor pending;  // (2B, T, D) bf16: the last block's feed-forward branch, not yet added to x
  int64_t column = 0;
  for (const auto& module : *blocks) {
    TransformerBlockImpl::PairModulations mods;
    for (auto& m : mods) m = products.narrow(1, (column++) * width, width);  // (B, 2D) views
    std::tie(x, pending) = module->as<TransformerBlockImpl>()->forward_pair_fused(x, pending, mods, key_padding_mask);
  }
  return lf::kernels::residual_add(x, pending);  // (2B, T, D) fp32
}

torch::Tensor InterDenoiserImpl::adaln_products(const torch::Tensor& emb) {
  std::vector<torch::Tensor> sources;  // weight, bias of every AdaLN linear, in the stack's order
  for (const auto& module : *blocks)
    for (auto* adaln : module->as<TransformerBlockImpl>()->pair_adalns()) {
      sources.push_back(adaln->emb_linear->weight);
      sources.push_back(adaln->emb_linear->bias);
    }
  std::vector<std::pair<const void*, int64_t>> signature;
  signature.reserve(sources.size());
  for (const auto& t : sources) signature.emplace_back(t.data_ptr(), static_cast<int64_t>(t._version()));
  auto& st = adaln_stack_;
  if (!st.weight.defined() || st.weight.device() != emb.device() || st.signature != signature) {
    torch::NoGradGuard no_grad;
    std::vector<torch::Tensor> w, b;
    for (size_t i = 0; i < sources.size(); i += 2) {
      w.push_back(sources[i].detach());
      b.push_back(sources[i + 1].detach());
    }
    st.weight = torch::cat(w, 0).to(emb.device());  // (L * 8D, E)
    st.bias = torch::cat(b, 0).to(emb.device());    // (L * 8D)
    st.signature = std::move(signature);
  }
  return torch::addmm(st.bias, torch::silu(emb), st.weight.t());  // (B, L * 8D)
}

InterDiffusionImpl::InterDiffusionImpl(const DenoiserOptions& o) { net = register_module("net", InterDenoiser(o)); }

}  // namespace lf::model
