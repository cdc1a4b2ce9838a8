#include "lf/model/inference.h"

#include "lf/core/cuda_graph.h"
#include "lf/core/error.h"
#include "lf/model/blocks.h"
#include "lf/kernels/fused_ops.h"

namespace lf::model {

void InferenceConfig::visit_fields(lf::FieldVisitor& v) {
  v.field("precision", precision,
          {"exact: fp32 (the reference's numbers); fast: the denoiser in bf16 (text path, sampler and guidance "
           "stay fp32)", {}, {"exact", "fast"}});
  v.field("tf32", tf32, {"CUDA: let fp32 matrix products use TF32 tensor cores (exact mode only changes by ~1e-3)"});
  v.field("attention", attention,
          {"attention kernel: auto (fused where libtorch >= 2.1 has it), fused, matmul (matmul-softmax-matmul)", {},
           {"auto", "fused", "matmul"}});
  v.field("cuda_graph", cuda_graph, {"CUDA: capture each denoiser call once per shape and replay it every step"});
  v.field("kernels", kernels,
          {"fast mode on CUDA: auto (lf's fused residual-add/LayerNorm/AdaLN kernel where built, the attention's "
           "zero slot applied after one cuDNN/flash call with libtorch >= 2.5), torch (LibTorch's ops only)", {},
           {"auto", "torch"}});
}

void InferenceConfig::validate() const {
  LF_CHECK(precision == "exact" || precision == "fast", "precision: got \"{}\", expected exact or fast", precision);
  LF_CHECK(attention == "auto" || attention == "fused" || attention == "matmul",
           "attention: got \"{}\", expected auto, fused or matmul", attention);
  LF_CHECK(kernels == "auto" || kernels == "torch", "kernels: got \"{}\", expected auto or torch", kernels);
}

std::string describe(const InferencePlan& plan) {
  return fmt::format("{}{}{}{}{}{}", plan.compute_dtype == torch::kBFloat16 ? "fast" : "exact",
                     plan.tf32 ? "+tf32" : "", plan.fused_attention ? "+fused_attention" : "",
                     plan.cuda_graph ? "+cuda_graph" : "", plan.lf_kernels ? "+lf_kernels" : "",
                     plan.flash_zero_slot ? "+flash_zero_slot" : "");
}

std::vector<torch::Tensor> low_precision_parameters(InterGen& net) {
  std::vector<torch::Tensor> out;
  for (const auto& block : *net->decoder->net->blocks) {
    auto* b = block->as<TransformerBlockImpl>();
    for (auto* mha : {b->sa_block->attention.get(), b->ca_block->attention.get()})
      for (auto& p : mha->parameters()) out.push_back(p);  // in_proj_weight/bias, out_proj.weight/bias
    for (auto& p : b->ffn->linear1->parameters()) out.push_back(p);
    for (auto& p : b->ffn->linear2->parameters()) out.push_back(p);
  }
  return out;
}

InferencePlan apply_inference(InterGen& net, const InferenceConfig& cfg, torch::Device device) {
  cfg.validate();
  InferencePlan plan;
  plan.compute_dtype = cfg.precision == "fast" ? torch::kBFloat16 : torch::kFloat32;
  {
    torch::NoGradGuard no_grad;
    for (auto& p : low_precision_parameters(net))
      if (p.scalar_type() != plan.compute_dtype) p.set_data(p.data().to(plan.compute_dtype));
  }

  const bool want_fused = cfg.attention != "matmul";
  plan.fused_attention = want_fused && lf::text::fused_attention_available();
  if (cfg.attention == "fused" && !plan.fused_attention)
    plan.notes.push_back(fmt::format("inference.attention: fused was asked for, but libtorch {} has no "
                                     "scaled_dot_product_attention (>= 2.1); using matmul-softmax-matmul",
                                     TORCH_VERSION));
  for (auto& m : net->modules(/*include_self=*/false))
    if (auto* mha = dynamic_cast<lf::text::MultiheadAttentionImpl*>(m.get())) mha->options.fused(plan.fused_attention);

  const bool fast_cuda = cfg.kernels == "auto" && plan.compute_dtype == torch::kBFloat16 && device.is_cuda();
  plan.lf_kernels = fast_cuda && lf::kernels::lf_kernels_built();
  plan.flash_zero_slot = fast_cuda && plan.fused_attention && LF_HAVE_SDPA_LSE;
  if (fast_cuda && !lf::kernels::lf_kernels_built())
    plan.notes.push_back("inference.kernels: this build has no lf CUDA kernels (no nvcc at configure time); "
                         "the AdaLNs run LibTorch's ops");
  for (const auto& block : *net->decoder->net->blocks) {
    auto* b = block->as<TransformerBlockImpl>();
    b->lf_kernels = plan.lf_kernels;
    for (auto* mha : {b->sa_block->attention.get(), b->ca_block->attention.get()})
      mha->options.lse_zero_slot(plan.flash_zero_slot);
  }

  plan.tf32 = cfg.tf32 && device.is_cuda();
  if (cfg.tf32 && !device.is_cuda()) plan.notes.push_back("inference.tf32: ignored on the CPU (no TF32 there)");
  at::globalContext().setFloat32MatmulPrecision(plan.tf32 ? "high" : "highest");

  plan.cuda_graph = cfg.cuda_graph && device.is_cuda() && lf::cuda_graphs_built();
  if (cfg.cuda_graph && device.is_cuda() && !lf::cuda_graphs_built())
    plan.notes.push_back("inference.cuda_graph: this build has no CUDA graph support (see the configure log); "
                         "running each step eagerly");
  return plan;
}

}  // namespace lf::model
