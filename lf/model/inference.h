// lf/model/inference.h — how the InterGen network runs when sampling: the precision mode, TF32 for
// fp32 matrix products on CUDA, the attention kernel and whether the sampler may replay one CUDA
// graph per denoiser call (lf/core/cuda_graph.h; lf/experiment/pipeline applies it, the model only
// carries the flag).
//
//   precision exact  fp32 everywhere (the reference's numbers; TF32 only when `tf32` is on).
//   precision fast   the denoiser's matrix products in bf16: the attention projections, the
//                    attention itself and the feed-forward layers (their weights are bf16 copies).
//                    The residual stream, LayerNorms, AdaLN modulation (1 + scale rounds to 1/128
//                    in bf16), embeddings and the output layer stay fp32, as do the text path (run
//                    once per prompt), the sampler, classifier-free guidance and the guidance terms.
//                    On CPUs with AVX512-BF16/AMX oneDNN runs these products several times faster.
//   kernels auto     (fast mode, CUDA, outside autograd) the blocks' residual add + LayerNorm +
//                    AdaLN modulations run as lf's fused kernel (lf/kernels/fused_ops.h, where the
//                    build has nvcc), and the attention's zero slot is applied after one cuDNN or
//                    flash call (libtorch >= 2.5) instead of being copied onto K and V; `torch`
//                    keeps LibTorch's ops only.
// Deviations from exact fp32 are measured in docs/benchmarks.md ("Inference modes").
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

#include "lf/core/config.h"
#include "lf/model/intergen.h"

namespace lf::model {

struct InferenceConfig : lf::Config {
  std::string precision = "exact";  ///< exact (fp32) | fast (bf16 denoiser)
  bool tf32 = false;                ///< CUDA: fp32 matrix products may use TF32 (10-bit mantissa inputs)
  std::string attention = "auto";   ///< auto (fused where libtorch has it) | fused | matmul
  bool cuda_graph = true;           ///< CUDA: capture each denoiser call once, replay it every step
  std::string kernels = "auto";     ///< fast mode on CUDA: auto (lf's fused kernels where built) | torch
  void visit_fields(lf::FieldVisitor& v) override;
  void validate() const override;
};

/// What apply_inference set up, and what the user should be told (printed by apps).
struct InferencePlan {
  torch::ScalarType compute_dtype = torch::kFloat32;  ///< of the denoiser's matrix products
  bool fused_attention = false;
  bool tf32 = false;
  bool cuda_graph = false;          ///< requested and possible on this device and build
  bool lf_kernels = false;          ///< the blocks' AdaLNs run lf's fused CUDA kernel (lf/kernels/fused_ops.h)
  bool flash_zero_slot = false;     ///< the zero key/value slot as out * sigmoid(logsumexp) after a cuDNN/flash call
  std::vector<std::string> notes;   ///< e.g. "attention: fused requested, this libtorch has none"
};

/// Puts `net` (already on `device`) into the mode `cfg` asks for: casts the denoiser's projection
/// and feed-forward weights to bf16 for `fast` (back to fp32 for `exact`: values then carry bf16's
/// rounding, which lf::experiment::InterGenPipeline::set_inference undoes from its fp32 copy), sets every attention module's kernel, and sets the process-wide TF32 switch on CUDA
/// (it stays off for `tf32: false`, so a later exact run in the same process is fp32 again).
InferencePlan apply_inference(InterGen& net, const InferenceConfig& cfg, torch::Device device);

/// The mode that runs, for reports: "exact" or "fast", then "+tf32", "+fused_attention", "+cuda_graph".
std::string describe(const InferencePlan& plan);
/// The denoiser parameters that fast mode keeps in bf16 (attention and feed-forward weights).
std::vector<torch::Tensor> low_precision_parameters(InterGen& net);

}  // namespace lf::model
