// lf/experiment/verify_eval.cpp — the evaluator and metric cases of `lf verify-reference`
// (golden README sections evaluator.ckpt, eval_*.npy, metric_*.npy, metrics.json): InterCLIP
// embeddings (lf/eval/evaluator.h) and the tools/eval.py metrics (lf/eval/metrics.h), each
// within 1e-4 of max |a - b| / max |b|. Called once from verify_reference() (verify.cpp).
#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "lf/core/error.h"
#include "lf/eval/evaluator.h"
#include "lf/eval/metrics.h"
#include "lf/experiment/verify.h"
#include "lf/io/checkpoint.h"
#include "lf/io/json.h"
#include "lf/io/npy.h"
#include "lf/io/yaml_doc.h"

namespace fs = std::filesystem;

namespace lf::experiment {

/// Converts a Lightning checkpoint into `work`; returns the archive path (verify.cpp's converter).
using ConvertFn = std::function<std::string(const fs::path& ckpt, const fs::path& work)>;

namespace {

constexpr double kTolEvalRel = 1e-4;  // embeddings and metric values, relative to max |expected|

CaseResult compare_rel(const std::string& name, const torch::Tensor& a, const torch::Tensor& b) {
  CaseResult c;
  c.name = name;
  c.tol = kTolEvalRel;
  c.note = "tol on max_rel";
  if (a.sizes() != b.sizes()) {
    c.max_abs = c.max_rel = INFINITY;
    c.note = fmt::format("shape {} vs expected {}", detail::shape_str(a.sizes().vec()), detail::shape_str(b.sizes().vec()));
    return c;
  }
  auto x = a.to(torch::kCPU).to(torch::kFloat64), y = b.to(torch::kCPU).to(torch::kFloat64);
  c.max_abs = x.numel() ? (x - y).abs().max().item<double>() : 0.0;
  const double scale = y.numel() ? y.abs().max().item<double>() : 0.0;
  c.max_rel = scale > 0 ? c.max_abs / scale : c.max_abs;
  c.passed = std::isfinite(c.max_rel) && c.max_rel <= kTolEvalRel;
  return c;
}

torch::Tensor scalars(const std::vector<double>& v) { return torch::tensor(v, torch::kFloat64); }

/// Evaluator sizes of a golden directory (`evaluator:` block, InterGen key names; defaults = released).
eval::EvaluatorConfig evaluator_config(const io::YamlDoc& y) {
  eval::EvaluatorConfig e;
  e.num_layers = y.get_int("evaluator.NUM_LAYERS", e.num_layers);
  e.num_heads = y.get_int("evaluator.NUM_HEADS", e.num_heads);
  e.latent_dim = y.get_int("evaluator.LATENT_DIM", e.latent_dim);
  e.ff_size = y.get_int("evaluator.FF_SIZE", e.ff_size);
  e.input_dim = y.get_int("evaluator.INPUT_DIM", e.input_dim);
  e.dropout = y.get_double("evaluator.DROPOUT", e.dropout);
  e.clip_width = y.get_int("evaluator.CLIP_WIDTH", e.clip_width);
  e.clip_vocab_size = y.get_int("evaluator.CLIP_VOCAB_SIZE", e.clip_vocab_size);
  e.clip_context_length = y.get_int("evaluator.CLIP_CONTEXT_LENGTH", e.clip_context_length);
  e.text_enc_layers = y.get_int("evaluator.TEXT_ENC_LAYERS", e.text_enc_layers);
  e.text_enc_heads = y.get_int("evaluator.TEXT_ENC_HEADS", e.text_enc_heads);
  e.text_enc_ff_size = y.get_int("evaluator.TEXT_ENC_FF_SIZE", e.ff_size);  // upstream: FF_SIZE
  e.emb_dim = y.get_int("evaluator.EMB_DIM", e.emb_dim);
  validate_all(e);
  return e;
}

struct Golden {
  fs::path dir;
  bool has(const char* f) const { return fs::exists(dir / f); }
  torch::Tensor npy(const char* f) const { return io::read_npy((dir / f).string()); }
};

void run_evaluator_cases(const Golden& g, const io::YamlDoc& y, const VerifyOptions& opt,
                         const std::function<void(CaseResult)>& add, const ConvertFn& convert) {
  fs::path ckpt = g.dir / fs::path(y.get_string("evaluator.CHECKPOINT", "evaluator.ckpt")).filename();
  if (!fs::exists(ckpt)) return;
  const bool motions = g.has("eval_motions.npy") && g.has("eval_lens.npy");
  const bool tokens = g.has("eval_tokens.npy");
  if (!motions && !tokens) return;
  fs::path work = opt.work_dir.empty() ? fs::temp_directory_path() / fmt::format("lf_verify_eval_{}", ::getpid())
                                       : fs::path(opt.work_dir);
  fs::create_directories(work);
  eval::InterCLIP model(evaluator_config(y));
  io::load_state_dict(*model, io::load_tensor_archive(convert(ckpt, work)), /*strict=*/true);
  if (opt.work_dir.empty()) {
    std::error_code ec;
    fs::remove_all(work, ec);
  }
  torch::NoGradGuard no_grad;
  if (motions && g.has("eval_motion_emb.npy"))
    add(compare_rel("eval_motion_emb", model->encode_motion(g.npy("eval_motions.npy"), g.npy("eval_lens.npy")),
                    g.npy("eval_motion_emb.npy")));
  if (tokens && g.has("eval_text_emb.npy"))
    add(compare_rel("eval_text_emb", model->encode_text(g.npy("eval_tokens.npy")), g.npy("eval_text_emb.npy")));
  if (!motions) return;
  auto m = g.npy("eval_motions.npy"), lens = g.npy("eval_lens.npy");
  if (tokens && (g.has("eval_co_motion_emb.npy") || g.has("eval_co_text_emb.npy") || g.has("eval_co_order.npy"))) {
    auto co = model->co_embeddings(m, lens, g.npy("eval_tokens.npy").narrow(0, 0, m.size(0)));
    if (g.has("eval_co_order.npy")) {
      CaseResult c = compare_rel("eval_co_order", co.order, g.npy("eval_co_order.npy").to(torch::kLong));
      c.tol = 0;
      c.note = "exact";
      c.passed = c.passed && c.max_abs == 0;
      add(c);
    }
    if (g.has("eval_co_motion_emb.npy")) add(compare_rel("eval_co_motion_emb", co.motion_emb, g.npy("eval_co_motion_emb.npy")));
    if (g.has("eval_co_text_emb.npy")) add(compare_rel("eval_co_text_emb", co.text_emb, g.npy("eval_co_text_emb.npy")));
  }
  if (g.has("eval_motion_only_emb.npy"))
    add(compare_rel("eval_motion_only_emb", model->motion_embeddings(m, lens), g.npy("eval_motion_only_emb.npy")));
}

void run_metric_cases(const Golden& g, const std::function<void(CaseResult)>& add) {
  if (!g.has("metrics.json")) return;
  const io::Json j = io::read_json((g.dir / "metrics.json").string());
  auto num = [&](const char* k) { return j.at(k).as_number(); };
  const int64_t batch = j.contains("batch_size") ? j.at("batch_size").as_int() : eval::kEvalBatchSize;
  const double scale = j.contains("emb_scale") ? num("emb_scale") : eval::kEmbScale;
  const bool gen = g.has("metric_gen_emb.npy"), gt = g.has("metric_gt_emb.npy");
  if (gen && g.has("metric_text_emb.npy") && j.contains("r_precision")) {
    auto text = g.npy("metric_text_emb.npy");
    auto r = eval::matching_score(text, g.npy("metric_gen_emb.npy").narrow(0, 0, text.size(0)), batch);
    std::vector<double> want;
    for (const auto& v : j.at("r_precision").as_array()) want.push_back(v.as_number());
    add(compare_rel("metric_r_precision", scalars({r.r_precision.begin(), r.r_precision.end()}), scalars(want)));
    if (j.contains("mm_dist")) add(compare_rel("metric_mm_dist", scalars({r.mm_dist}), scalars({num("mm_dist")})));
  }
  if (gen && gt && j.contains("fid")) {
    auto f = eval::fid(g.npy("metric_gt_emb.npy"), g.npy("metric_gen_emb.npy"), scale);
    add(compare_rel("metric_fid", scalars({f.fid}), scalars({num("fid")})));
  }
  if (g.has("metric_div_idx.npy") && gen && gt) {
    auto idx = g.npy("metric_div_idx.npy");  // (2, 2, K): [gen|gt][first|second]
    if (j.contains("diversity_gen"))
      add(compare_rel("metric_diversity_gen",
                      scalars({eval::diversity(g.npy("metric_gen_emb.npy"), idx[0][0], idx[0][1], scale)}),
                      scalars({num("diversity_gen")})));
    if (j.contains("diversity_gt"))
      add(compare_rel("metric_diversity_gt",
                      scalars({eval::diversity(g.npy("metric_gt_emb.npy"), idx[1][0], idx[1][1], scale)}),
                      scalars({num("diversity_gt")})));
  }
  if (g.has("metric_mm_emb.npy") && g.has("metric_mm_idx.npy") && j.contains("multimodality")) {
    auto idx = g.npy("metric_mm_idx.npy");  // (2, K)
    add(compare_rel("metric_multimodality", scalars({eval::multimodality(g.npy("metric_mm_emb.npy"), idx[0], idx[1])}),
                    scalars({num("multimodality")})));
  }
  if (j.contains("metric_statistics_example")) {
    const auto& ex = j.at("metric_statistics_example");
    const auto& rows = ex.at("values").as_array();
    std::vector<double> got, want;
    for (size_t col = 0; col < ex.at("mean").size(); ++col) {
      std::vector<double> v;
      for (const auto& row : rows) v.push_back(row[col].as_number());
      auto ci = eval::ci95(v);
      got.insert(got.end(), {ci.mean, ci.half_width});
      want.insert(want.end(), {ex.at("mean")[col].as_number(), ex.at("conf_interval")[col].as_number()});
    }
    add(compare_rel("metric_ci95", scalars(got), scalars(want)));
  }
}

}  // namespace

/// Entry point used by verify_reference (declared there): every evaluator / metric case whose
/// files are present in dir.
void run_eval_reference_cases(const fs::path& dir, const io::YamlDoc& y, const VerifyOptions& opt,
                              const std::function<void(CaseResult)>& add, const ConvertFn& convert) {
  Golden g{dir};
  run_evaluator_cases(g, y, opt, add, convert);
  run_metric_cases(g, add);
}

}  // namespace lf::experiment
