#include "lf/experiment/verify.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "lf/core/error.h"
#include "lf/core/strings.h"
#include "lf/diffusion/config.h"
#include "lf/diffusion/schedule.h"
#include "lf/experiment/pipeline.h"
#include "lf/io/json.h"
#include "lf/io/atomic_file.h"
#include "lf/io/npy.h"
#include "lf/io/sha256.h"
#include "lf/io/yaml_doc.h"
#include "lf/motion/normalizer.h"
#include "lf/motion/preprocess.h"

#ifndef LF_SOURCE_DIR
#define LF_SOURCE_DIR "."
#endif

namespace fs = std::filesystem;

namespace lf::experiment {
namespace {

// Tolerances on max abs error (fp32, CPU), as the issue and the golden README specify.
constexpr double kTolForward = 1e-4;  // text condition, one denoiser call
constexpr double kTolDdim = 1e-3;     // the 50-step DDIM + CFG output
constexpr double kTolSchedule = 1e-12;
constexpr double kTolMotion = 1e-5;
constexpr size_t kSha256HexChars = 64;

CaseResult compare(const std::string& name, const torch::Tensor& a, const torch::Tensor& b, double tol) {
  CaseResult c;
  c.name = name;
  c.tol = tol;
  if (a.sizes() != b.sizes()) {
    c.max_abs = c.max_rel = INFINITY;
    c.note = fmt::format("shape {} vs expected {}", detail::shape_str(a.sizes().vec()),
                         detail::shape_str(b.sizes().vec()));
    return c;
  }
  auto x = a.to(torch::kCPU).to(torch::kFloat64), y = b.to(torch::kCPU).to(torch::kFloat64);
  c.max_abs = x.numel() ? (x - y).abs().max().item<double>() : 0.0;
  double scale = y.numel() ? y.abs().max().item<double>() : 0.0;
  c.max_rel = scale > 0 ? c.max_abs / scale : c.max_abs;
  c.passed = c.max_abs <= tol;
  return c;
}

/// The model sizes of a golden directory (InterGen key names; CLIP sizes default to the real model).
model::ModelConfig model_config(const io::YamlDoc& y) {
  model::ModelConfig m;
  m.num_layers = y.get_int("model.NUM_LAYERS");
  m.num_heads = y.get_int("model.NUM_HEADS");
  m.latent_dim = y.get_int("model.LATENT_DIM");
  m.ff_size = y.get_int("model.FF_SIZE");
  m.input_dim = y.get_int("model.INPUT_DIM");
  m.dropout = y.get_double("model.DROPOUT", m.dropout);
  m.clip_width = y.get_int("model.CLIP_WIDTH", m.clip_width);
  m.clip_layers = y.get_int("model.CLIP_LAYERS", m.clip_layers);
  m.clip_heads = y.get_int("model.CLIP_HEADS", m.clip_heads);
  m.clip_vocab_size = y.get_int("model.CLIP_VOCAB_SIZE", m.clip_vocab_size);
  m.clip_context_length = y.get_int("model.CLIP_CONTEXT_LENGTH", m.clip_context_length);
  m.text_enc_layers = y.get_int("model.TEXT_ENC_LAYERS", m.text_enc_layers);
  m.text_enc_heads = y.get_int("model.TEXT_ENC_HEADS", m.text_enc_heads);
  m.text_enc_ff_size = y.get_int("model.TEXT_ENC_FF_SIZE", m.text_enc_ff_size);
  validate_all(m);
  return m;
}

diffusion::DiffusionConfig diffusion_config(const io::YamlDoc& y) {
  diffusion::DiffusionConfig d;
  d.diffusion_steps = y.get_int("model.DIFFUSION_STEPS", d.diffusion_steps);
  d.beta_schedule = y.get_string("model.BETA_SCHEDULER", d.beta_schedule);
  d.strategy = y.get_string("model.STRATEGY", d.strategy);
  d.cfg_weight = y.get_double("model.CFG_WEIGHT", d.cfg_weight);
  d.eta = y.get_double("ddim.eta", d.eta);
  if (y.has("ddim.timestep_respacing")) d.strategy = y.get_string("ddim.timestep_respacing");
  validate_all(d);
  return d;
}

std::string find_vocab(const fs::path& dir, const std::string& given) {
  if (!given.empty()) return given;
  if (const char* env = std::getenv("LF_CLIP_VOCAB")) return env;
  for (fs::path p : {dir / "../../data/clip/bpe_simple_vocab_16e6.txt.gz",
                     fs::path("../shared/data/clip/bpe_simple_vocab_16e6.txt.gz")})
    if (fs::exists(p)) return p.string();
  return "";
}

std::vector<std::string> read_lines(const fs::path& p) {
  std::string all = io::read_file(p.string());
  std::vector<std::string> out;
  size_t s = 0;
  while (s < all.size()) {
    size_t e = all.find('\n', s);
    if (e == std::string::npos) e = all.size();
    out.push_back(all.substr(s, e - s));
    s = e + 1;
  }
  return out;
}

class Runner {
 public:
  Runner(const fs::path& dir, const VerifyOptions& opt) : dir_(dir), opt_(opt) {}
  std::vector<CaseResult> results;

  bool has(const char* f) const { return fs::exists(dir_ / f); }
  torch::Tensor npy(const char* f) const { return io::read_npy((dir_ / f).string()); }
  void add(CaseResult c) {
    if (opt_.on_case) opt_.on_case(c);
    results.push_back(std::move(c));
  }

 private:
  fs::path dir_;
  const VerifyOptions& opt_;
};

/// $LF_PYTHON, else the first of python3 (PATH) and /usr/bin/python3 that can import torch.
std::string find_python_with_torch() {
  if (const char* env = std::getenv("LF_PYTHON"); env && *env) return env;
  for (const char* cand : {"python3", "/usr/bin/python3"}) {
    std::string probe = fmt::format("'{}' -c 'import torch' >/dev/null 2>&1", cand);
    if (std::system(probe.c_str()) == 0) return cand;
  }
  throw Error("no python3 that can import torch was found for scripts/convert_intergen.py "
              "(install python3-torch, or pass --python / set LF_PYTHON)");
}

std::string convert_checkpoint(const fs::path& ckpt, const VerifyOptions& opt, const fs::path& work) {
  std::string script = opt.converter.empty() ? std::string(LF_SOURCE_DIR) + "/scripts/convert_intergen.py" : opt.converter;
  LF_CHECK(fs::exists(script), "checkpoint converter not found: {} (pass --converter)", script);
  fs::path out = work / (ckpt.stem().string() + ".lf.pt");
  std::string python = opt.python.empty() ? find_python_with_torch() : opt.python;
  std::string cmd = fmt::format("'{}' '{}' '{}' '{}' >&2", python, script, ckpt.string(), out.string());
  int rc = std::system(cmd.c_str());
  LF_CHECK(rc == 0 && fs::exists(out), "{}: conversion failed (command: {})", ckpt.string(), cmd);
  return out.string();
}

/// Every file the set's SHA256SUMS lists must be there with its digest: a missing or damaged
/// golden file is a failed case, never a silently skipped one (the cases below run only for the
/// files that exist). One case per problem file, then one for the whole list.
void run_file_cases(Runner& r, const fs::path& dir) {
  CaseResult all;
  all.name = "golden_files";
  const fs::path sums = dir / "SHA256SUMS";
  if (!fs::exists(sums)) {
    all.note = "no SHA256SUMS: the set's file list is unknown, so a missing file cannot be told from a case it lacks";
    r.add(all);
    return;
  }
  int64_t listed = 0, good = 0;
  for (const auto& raw : read_lines(sums)) {
    const auto line = trim(raw);
    if (line.empty()) continue;
    ++listed;
    const auto sp = line.find_first_of(" \t");
    LF_CHECK(sp == kSha256HexChars && line.size() > sp + 1, "{}: line {} is not '<sha256>  <file>'", sums.string(), listed);
    std::string name = trim(line.substr(sp + 1));
    if (!name.empty() && name.front() == '*') name.erase(0, 1);  // sha256sum's binary-mode marker
    CaseResult c;
    c.name = "file " + name;
    if (!fs::exists(dir / name)) {
      c.note = "listed in SHA256SUMS but missing (an incomplete download or copy)";
    } else if (io::sha256_file((dir / name).string()) != line.substr(0, sp)) {
      c.note = "its SHA-256 differs from SHA256SUMS (a damaged or edited file)";
    } else {
      ++good;
      continue;
    }
    r.add(c);
  }
  all.passed = good == listed && listed > 0;
  all.note = fmt::format("{}/{} listed files present with their SHA-256", good, listed);
  r.add(all);
}

void run_schedule_cases(Runner& r, const diffusion::DiffusionConfig& d) {
  auto base = diffusion::make_schedule(d.beta_schedule, d.diffusion_steps);
  auto sp = diffusion::respace(base, diffusion::space_timesteps(d.diffusion_steps, d.strategy));
  if (r.has("schedule_betas.npy")) r.add(compare("schedule_betas", base.betas, r.npy("schedule_betas.npy"), kTolSchedule));
  if (r.has("schedule_alphas_cumprod.npy"))
    r.add(compare("schedule_alphas_cumprod", base.alphas_cumprod, r.npy("schedule_alphas_cumprod.npy"), kTolSchedule));
  if (r.has("ddim_timestep_map.npy")) {
    auto tm = torch::tensor(sp.timestep_map, torch::kInt64);
    r.add(compare("ddim_timestep_map", tm, r.npy("ddim_timestep_map.npy"), 0));
  }
  if (r.has("ddim_alphas_cumprod.npy"))
    r.add(compare("ddim_alphas_cumprod", sp.alphas_cumprod, r.npy("ddim_alphas_cumprod.npy"), kTolSchedule));
}

void run_motion_cases(Runner& r) {
  if (!r.has("proc_raw_p1.npy") || !r.has("proc_raw_p2.npy")) return;
  auto raw1 = r.npy("proc_raw_p1.npy"), raw2 = r.npy("proc_raw_p2.npy");
  auto p1 = motion::process_person(raw1), p2 = motion::process_person(raw2);
  auto rel = motion::relative_transform(p1, p2);
  if (r.has("proc_out_p1.npy")) r.add(compare("proc_out_p1", p1.features, r.npy("proc_out_p1.npy"), kTolMotion));
  if (r.has("proc_out_p2.npy"))
    r.add(compare("proc_out_p2", motion::rigid_transform(rel, p2.features), r.npy("proc_out_p2.npy"), kTolMotion));
  if (r.has("proc_relative.npy")) r.add(compare("proc_relative", rel, r.npy("proc_relative.npy"), kTolMotion));
  if (r.has("proc_root_quat_init.npy"))
    r.add(compare("proc_root_quat_init", torch::stack({p1.root_quat_init.reshape(-1), p2.root_quat_init.reshape(-1)}),
                  r.npy("proc_root_quat_init.npy"), kTolMotion));
  if (r.has("proc_root_pos_init.npy"))
    r.add(compare("proc_root_pos_init",
                  torch::stack({p1.root_pos_init_xz.reshape(-1), p2.root_pos_init_xz.reshape(-1)}),
                  r.npy("proc_root_pos_init.npy"), kTolMotion));
  if (r.has("proc_mirror_p1.npy"))
    r.add(compare("proc_mirror_p1", motion::swap_left_right(raw1), r.npy("proc_mirror_p1.npy"), kTolMotion));
}

void run_tokens_case(Runner& r, const text::ClipTokenizer& tok, int64_t context, const fs::path& dir) {
  if (!r.has("tokens.npy") || !(r.has("prompts.json") || r.has("prompts.txt"))) return;
  std::vector<std::string> prompts;
  if (r.has("prompts.json")) {
    const io::Json list = io::read_json((dir / "prompts.json").string());
    for (const auto& p : list.as_array()) prompts.push_back(p.as_string());
  } else {
    prompts = read_lines(dir / "prompts.txt");
  }
  auto expected = r.npy("tokens.npy").to(torch::kInt64);
  auto got = tok.tokenize(prompts, context, /*truncate=*/true);
  CaseResult c = compare("tokens", got, expected, 0);
  if (got.sizes() == expected.sizes()) {
    int64_t rows_ok = (got == expected).all(1).sum().item<int64_t>();
    c.note = fmt::format("{}/{} prompts exact", rows_ok, expected.size(0));
  }
  r.add(c);
}

void run_model_cases(Runner& r, InterGenPipeline& pipe, const io::YamlDoc& y, const diffusion::DiffusionConfig& d,
                     const fs::path& dir) {
  torch::NoGradGuard no_grad;
  auto& net = pipe.net();
  if (r.has("tokens.npy")) {
    auto tokens = r.npy("tokens.npy").to(torch::kInt64);
    if (r.has("clip_out.npy")) {
      auto exp = r.npy("clip_out.npy");
      r.add(compare("clip_out", net->clip_features(tokens.slice(0, 0, exp.size(0))), exp, kTolForward));
    }
    if (r.has("text_cond.npy")) {
      auto exp = r.npy("text_cond.npy");
      r.add(compare("text_cond", pipe.encode_tokens(tokens.slice(0, 0, exp.size(0))), exp, kTolForward));
    }
  }
  if (r.has("den_x.npy") && r.has("den_t.npy") && r.has("den_cond.npy")) {
    auto x = r.npy("den_x.npy"), t = r.npy("den_t.npy").to(torch::kInt64), c = r.npy("den_cond.npy");
    if (r.has("den_out_nomask.npy"))
      r.add(compare("denoiser_nomask", net->denoise(x, t, c), r.npy("den_out_nomask.npy"), kTolForward));
    if (r.has("den_out_mask.npy") && r.has("den_mask.npy")) {
      auto mask = r.npy("den_mask.npy").select(-1, 0);  // (B, T) 1 = valid
      r.add(compare("denoiser_mask", net->denoise(x, t, c, mask), r.npy("den_out_mask.npy"), kTolForward));
    }
  }
  if (r.has("ddim_xT.npy") && (r.has("ddim_out.npy") || r.has("ddim_x0_steps.npy"))) {
    auto xT = r.npy("ddim_xT.npy");
    torch::Tensor cond;
    std::vector<std::string> prompts;
    if (y.has("ddim.prompts")) prompts = y.get_string_list("ddim.prompts");
    else if (r.has("ddim_prompts.txt")) prompts = read_lines(dir / "ddim_prompts.txt");
    while (!prompts.empty() && static_cast<int64_t>(prompts.size()) > xT.size(0)) prompts.pop_back();
    if (pipe.has_tokenizer() && static_cast<int64_t>(prompts.size()) == xT.size(0)) {
      cond = pipe.encode_texts(prompts);  // end to end: our tokenizer and text encoder
      if (r.has("ddim_cond.npy")) r.add(compare("ddim_cond", cond, r.npy("ddim_cond.npy"), kTolForward));
    } else {
      LF_CHECK(r.has("ddim_cond.npy"), "{}: DDIM case needs prompts + a CLIP vocabulary, or ddim_cond.npy", dir.string());
      cond = r.npy("ddim_cond.npy");
    }
    std::vector<torch::Tensor> x0_steps;  // sample 0 at each iteration
    diffusion::SampleOptions opt;
    opt.on_step = [&](const diffusion::StepState& s) {
      x0_steps.push_back(s.x0[0].to(torch::kCPU).clone());
      return true;
    };
    auto res = pipe.sample(cond, xT, d, opt, nullptr);
    if (r.has("ddim_x0_steps.npy"))
      r.add(compare("ddim_x0_steps", torch::stack(x0_steps), r.npy("ddim_x0_steps.npy"), kTolDdim));
    if (r.has("ddim_out.npy")) r.add(compare("ddim_out", res.x0, r.npy("ddim_out.npy"), kTolDdim));
    if (r.has("ddim_out_denorm.npy") && r.has("global_mean.npy") && r.has("global_std.npy")) {
      auto norm = motion::Normalizer::from_files((dir / "global_mean.npy").string(), (dir / "global_std.npy").string());
      auto x = res.x0.to(torch::kCPU);
      auto den = norm.denormalize(x.view({x.size(0), x.size(1), 2, -1}));
      r.add(compare("ddim_out_denorm", den, r.npy("ddim_out_denorm.npy"), kTolDdim));
    }
  }
}

}  // namespace

// verify_eval.cpp: the evaluator (InterCLIP) and metric cases.
void run_eval_reference_cases(const fs::path& dir, const io::YamlDoc& y, const VerifyOptions& opt,
                              const std::function<void(CaseResult)>& add,
                              const std::function<std::string(const fs::path&, const fs::path&)>& convert);
// verify_losses.cpp: the training-objective cases (loss_given_* / loss_network_*).
void run_loss_cases(const fs::path& dir, model::InterGen* net, const std::function<void(CaseResult)>& add);

std::string format_case(const CaseResult& c) {
  return fmt::format("{:<24} max_abs {:<11.3e} max_rel {:<11.3e} tol {:<9.1e} {}{}", c.name, c.max_abs,
                     c.max_rel, c.tol, c.passed ? "PASS" : "FAIL", c.note.empty() ? "" : "  " + c.note);
}

std::vector<CaseResult> verify_reference(const std::string& dir_s, const VerifyOptions& opt) {
  fs::path dir(dir_s);
  LF_CHECK(fs::is_directory(dir), "{}: not a directory", dir_s);
  LF_CHECK(fs::exists(dir / "config.yaml"), "{}: no config.yaml (expected the golden-set format)", dir_s);
  auto y = io::YamlDoc::load((dir / "config.yaml").string());
  Runner r(dir, opt);
  run_file_cases(r, dir);

  auto d = diffusion_config(y);
  run_schedule_cases(r, d);
  run_motion_cases(r);

  std::string vocab = find_vocab(dir, opt.vocab);
  if (!vocab.empty())
    run_tokens_case(r, text::ClipTokenizer::from_file(vocab), y.get_int("text.context_length", 77), dir);

  std::string ckpt_name = y.get_string("model.CHECKPOINT", "checkpoint.ckpt");
  fs::path ckpt = dir / fs::path(ckpt_name).filename();
  if (fs::exists(ckpt)) {
    fs::path work = opt.work_dir.empty() ? fs::temp_directory_path() / fmt::format("lf_verify_{}", ::getpid())
                                         : fs::path(opt.work_dir);
    fs::create_directories(work);
    std::string converted = convert_checkpoint(ckpt, opt, work);
    InterGenPipeline pipe(model_config(y), converted, torch::kCPU);
    if (!vocab.empty()) pipe.set_tokenizer(vocab);
    run_model_cases(r, pipe, y, d, dir);
    run_loss_cases(dir, &pipe.net(), [&](CaseResult c) { r.add(std::move(c)); });
    if (opt.work_dir.empty()) {
      std::error_code ec;
      fs::remove_all(work, ec);
    }
  }
  run_eval_reference_cases(dir, y, opt, [&](CaseResult c) { r.add(std::move(c)); },
                           [&](const fs::path& ck, const fs::path& w) { return convert_checkpoint(ck, opt, w); });
  return r.results;
}

}  // namespace lf::experiment
