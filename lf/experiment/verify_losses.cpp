// lf/experiment/verify_losses.cpp — the training-objective cases of `lf verify-reference`:
// lf::train::training_losses against the golden losses.json (README "losses.json"), every term of
// `given_prediction` (stand-in model returning loss_pred.npy) as loss_given_<key> and of
// `network_prediction` (the checkpoint's denoiser) as loss_network_<key>, each within 1e-4
// relative; plus the normalised target and the network output inside the loss call.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <functional>

#include "lf/diffusion/schedule.h"
#include "lf/experiment/verify.h"
#include "lf/io/json.h"
#include "lf/io/npy.h"
#include "lf/model/intergen.h"
#include "lf/motion/normalizer.h"
#include "lf/train/losses.h"

namespace fs = std::filesystem;

namespace lf::experiment {
namespace {

constexpr double kLossRelTol = 1e-4;    // every loss term, relative
constexpr double kLossTensorTol = 1e-4; // target / network output inside the loss call, max abs

CaseResult scalar_case(const std::string& name, double got, double want) {
  CaseResult c;
  c.name = name;
  c.tol = kLossRelTol;
  c.max_abs = std::abs(got - want);
  c.max_rel = want == 0 ? std::abs(got) : c.max_abs / std::abs(want);
  c.passed = std::isfinite(got) && c.max_rel <= kLossRelTol;
  c.note = fmt::format("got {:.9g} want {:.9g} (tol on max_rel)", got, want);
  return c;
}

CaseResult tensor_case(const std::string& name, const torch::Tensor& a, const torch::Tensor& b) {
  CaseResult c;
  c.name = name;
  c.tol = kLossTensorTol;
  if (a.sizes() != b.sizes()) {
    c.max_abs = c.max_rel = INFINITY;
    c.note = "shape mismatch";
    return c;
  }
  auto x = a.to(torch::kFloat64), y = b.to(torch::kFloat64);
  c.max_abs = (x - y).abs().max().item<double>();
  double scale = y.abs().max().item<double>();
  c.max_rel = scale > 0 ? c.max_abs / scale : c.max_abs;
  c.passed = c.max_abs <= kLossTensorTol;
  return c;
}

void add_terms(const std::string& prefix, const train::LossTerms& terms, const io::Json& expected,
               double inter_total, const std::function<void(CaseResult)>& add) {
  for (const auto& [key, value] : terms.named()) {
    if (key == "inter_total" ? std::isnan(inter_total) : !expected.contains(key)) continue;
    double want = key == "inter_total" ? inter_total : expected.at(key).as_number();
    add(scalar_case(prefix + key, value.item<double>(), want));
  }
}

}  // namespace

// Declared in verify.cpp (the loss hook); `net` is the checkpoint's model (eval mode, CPU).
void run_loss_cases(const fs::path& dir, model::InterGen* net, const std::function<void(CaseResult)>& add) {
  for (const char* f : {"losses.json", "loss_motions_raw.npy", "loss_t.npy", "loss_noise.npy", "loss_mask.npy",
                        "global_mean.npy", "global_std.npy"})
    if (!fs::exists(dir / f)) return;
  auto npy = [&](const char* f) { return io::read_npy((dir / f).string()); };
  const auto json = io::read_json((dir / "losses.json").string());
  auto norm = motion::Normalizer::from_files((dir / "global_mean.npy").string(), (dir / "global_std.npy").string());
  auto raw = npy("loss_motions_raw.npy");               // (B, T, 524) unnormalised
  auto t = npy("loss_t.npy").to(torch::kInt64);         // (B,)
  auto noise = npy("loss_noise.npy");                   // (B, T, 524)
  auto mask = npy("loss_mask.npy").select(-1, 0);       // (B, T)
  const int64_t steps = json.contains("diffusion_steps") ? json.at("diffusion_steps").as_int() : 1000;
  auto schedule = diffusion::make_schedule("cosine", steps);
  train::TrainingLossOptions opt;
  if (json.contains("T_BAR")) opt.t_bar = json.at("T_BAR").as_int();
  torch::NoGradGuard no_grad;

  if (json.contains("given_prediction") && fs::exists(dir / "loss_pred.npy")) {
    auto pred = npy("loss_pred.npy");
    train::ModelFn given = [&](const torch::Tensor&, const torch::Tensor&, const torch::Tensor&) { return pred; };
    auto r = train::training_losses(given, schedule, norm, raw, t, noise, mask, opt);
    if (fs::exists(dir / "loss_target.npy")) add(tensor_case("loss_target", r.target, npy("loss_target.npy")));
    double inter = json.contains("given_prediction_inter_total") ? json.at("given_prediction_inter_total").as_number()
                                                                 : NAN;
    add_terms("loss_given_", r.terms, json.at("given_prediction"), inter, add);
  }
  if (net && json.contains("network_prediction") && fs::exists(dir / "loss_cond.npy")) {
    auto cond = npy("loss_cond.npy");
    train::ModelFn model = [&](const torch::Tensor& x, const torch::Tensor& tt, const torch::Tensor& m) {
      return (*net)->denoise(x, tt, cond, m);
    };
    auto r = train::training_losses(model, schedule, norm, raw, t, noise, mask, opt);
    if (fs::exists(dir / "loss_net_out.npy")) add(tensor_case("loss_network_pred", r.pred, npy("loss_net_out.npy")));
    double inter = json.contains("network_prediction_inter_total")
                       ? json.at("network_prediction_inter_total").as_number() : NAN;
    add_terms("loss_network_", r.terms, json.at("network_prediction"), inter, add);
  }
}

}  // namespace lf::experiment
