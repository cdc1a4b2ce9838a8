// lf/train/trainer.cpp — the training loop, checkpoints and resume (see trainer.h); the configs'
// fields and the learning-rate schedule are in train_config.cpp.
#include "lf/train/trainer.h"


#include <chrono>
#include <deque>
#include <future>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>

#include "lf/core/error.h"
#include "lf/core/interrupt.h"
#include "lf/core/random.h"
#include "lf/diffusion/schedule.h"
#include "lf/dist/group.h"
#include "lf/io/checkpoint.h"
#include "lf/io/json.h"
#include "lf/io/npy.h"
#include "lf/io/yaml_config.h"
#include "lf/motion/features.h"
#include "lf/train/amp.h"
#include "lf/train/step_draws.h"

namespace fs = std::filesystem;

namespace lf::train {
namespace {

constexpr uint64_t kSeedStride = 1000003;  // step generators: seed * stride + step
constexpr uint64_t kValSeedOffset = 777;   // the validation batch's generator
constexpr uint64_t kRankDropoutStride = 7919;  // rank r's dropout generator: step seed + r * stride
constexpr const char* kFormat = "lf-train-checkpoint";

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

std::pair<torch::Tensor, torch::Tensor> feature_stats(const std::vector<data::InterHumanBatch>& batches,
                                                      double std_floor) {
  LF_CHECK(!batches.empty(), "feature_stats: no batches");
  std::vector<torch::Tensor> rows;
  for (const auto& b : batches) {
    auto persons = motion::split_pair(b.motions);               // (B, T, 2, 262)
    auto valid = b.mask.to(torch::kBool);                       // (B, T)
    rows.push_back(persons.index({valid}).reshape({-1, motion::kFeatDim}).to(torch::kFloat64));  // (N*2, 262)
  }
  auto all = torch::cat(rows);
  LF_CHECK(all.size(0) >= 2, "feature_stats: fewer than two valid frames");
  auto mean = all.mean(0), std = all.std(0, /*unbiased=*/false).clamp_min(std_floor);
  return {mean.to(torch::kFloat32), std.to(torch::kFloat32)};
}

// ---- state ----------------------------------------------------------------------------------

struct Trainer::State {
  TrainConfig cfg;
  TokenizeFn tokenize;
  std::shared_ptr<dist::Group> group;  // data parallel: this rank's place (a world of one by default)
  torch::Device device{torch::kCPU};
  std::unique_ptr<ClipDataset> clips;
  std::unique_ptr<data::InterHumanDataset> ih_train, ih_val;
  model::InterGen net{nullptr};
  std::vector<torch::Tensor> params;  // trainable (everything but the frozen CLIP tower)
  std::vector<std::string> param_names;
  std::unique_ptr<torch::optim::AdamW> opt;
  std::vector<torch::Tensor> ema;     // EMA of `params` (empty = off)
  std::optional<motion::Normalizer> norm;
  diffusion::Schedule schedule;
  std::map<std::string, std::pair<torch::Tensor, int64_t>> text_cache;  // caption -> (ln_final (L, W), EOT)
  int64_t step = 0;
  data::InterHumanBatch val_batch;
  std::vector<std::pair<std::string, io::Json>> extra_meta;  // set_checkpoint_meta
  torch::Tensor val_t, val_noise;

  /// One step's random draws for this rank's shard of the batch (lf/train/step_draws.h).
  using Prepared = StepDraws;
  std::deque<std::pair<int64_t, std::future<Prepared>>> ahead;  // (draw step, its batch) in step order

  uint64_t step_seed(int64_t draw_step) const {
    return static_cast<uint64_t>(cfg.seed) * kSeedStride + static_cast<uint64_t>(draw_step);
  }
  int64_t draw_step_of(int64_t step_index) const { return cfg.overfit_batch ? 0 : step_index; }
  Prepared prepare(int64_t draw_step) { return draw(cfg.batch_size, step_seed(draw_step), false); }
  Prepared draw(int64_t n, uint64_t seed, bool val) {
    const data::InterHumanDataset* ds = clips ? nullptr : (val ? ih_val : ih_train).get();
    const ItemFn item = [&](int64_t k, torch::Generator& g) { return clips ? clips->get(k, g) : ds->get(k, g); };
    return draw_step(n, clips ? clips->size() : ds->size(), schedule.size(), seed,
                     dist::shard_range(n, group->rank(), group->size()), item);
  }
  /// The prepared draws of step `step_index`, keeping data_workers steps in flight.
  Prepared next(int64_t step_index) {
    if (cfg.data_workers == 0) return prepare(draw_step_of(step_index));
    if (!ahead.empty() && ahead.front().first != step_index) ahead.clear();  // e.g. after a resume
    for (int64_t k = static_cast<int64_t>(ahead.size()); k < cfg.data_workers; ++k) {
      const int64_t s = ahead.empty() ? step_index : ahead.back().first + 1;
      if (s >= cfg.steps) break;
      ahead.emplace_back(s, std::async(std::launch::async, [this, s] { return prepare(draw_step_of(s)); }));
    }
    if (ahead.empty()) return prepare(draw_step_of(step_index));
    auto p = ahead.front().second.get();
    ahead.pop_front();
    return p;
  }

  /// The statistics' batches (every rank draws them all, alike).
  data::InterHumanBatch draw_batch(int64_t n, torch::Generator& gen) {
    if (clips) return clips->sample_batch(n, gen);
    std::vector<int64_t> idx;
    for (int64_t i = 0; i < n; ++i) idx.push_back(randint(ih_train->size(), gen));
    return ih_train->get_batch(idx, gen);
  }

  /// clipTransEncoder + clip_ln at the EOT, with gradient; the frozen CLIP tower output is cached.
  torch::Tensor encode(const std::vector<std::string>& texts) {
    std::vector<torch::Tensor> feats;
    std::vector<int64_t> eot;
    for (const auto& t : texts) {
      auto it = text_cache.find(t);
      if (it == text_cache.end()) {
        torch::NoGradGuard ng;
        auto tokens = tokenize({t}).to(torch::kInt64);  // (1, L)
        auto f = net->clip_features(tokens.to(device))[0].detach();  // (L, W)
        it = text_cache.emplace(t, std::make_pair(f, tokens.argmax(-1).item<int64_t>())).first;
      }
      feats.push_back(it->second.first);
      eot.push_back(it->second.second);
    }
    auto h = net->clip_ln(net->clipTransEncoder(torch::stack(feats)));  // (B, L, W)
    const int64_t B = h.size(0), W = h.size(2);
    auto idx = torch::tensor(eot, torch::kInt64).to(device).view({B, 1, 1}).expand({B, 1, W});
    return h.gather(1, idx).squeeze(1);  // (B, W)
  }

  TrainingLossResult losses(const data::InterHumanBatch& b, const torch::Tensor& cond, const torch::Tensor& t,
                            const torch::Tensor& noise) {
    auto mask = length_mask(b.lengths, b.motions.size(1)).to(device);  // (B, T)
    ModelFn fn = [&](const torch::Tensor& x, const torch::Tensor& tt, const torch::Tensor& m) {
      AmpGuard amp(cfg.amp);
      return net->denoise(x, tt, cond, m).to(torch::kFloat32);
    };
    TrainingLossOptions o;
    o.t_bar = cfg.t_bar;
    o.weights = cfg.loss.w;
    if (group->size() > 1)  // this shard's share of the whole batch's loss
      o.totals = [this](double frames, double timesteps) {
        const auto v = group->all_reduce_sum({frames, timesteps});
        return BatchTotals{v[0], v[1]};
      };
    return training_losses(fn, schedule, *norm, b.motions.to(device), t, noise.to(device), mask, o);
  }

  void save_stats(const fs::path& dir) const {
    io::write_npy((dir / "global_mean.npy").string(), norm->mean());
    io::write_npy((dir / "global_std.npy").string(), norm->std());
  }
};

// ---- Trainer --------------------------------------------------------------------------------

Trainer::Trainer(TrainConfig cfg, TokenizeFn tokenize, std::shared_ptr<dist::Group> group)
    : s_(std::make_unique<State>()) {
  validate_all(cfg);
  LF_CHECK(static_cast<bool>(tokenize), "Trainer: no tokenizer given");
  auto& s = *s_;
  s.cfg = std::move(cfg);
  s.tokenize = std::move(tokenize);
  s.group = group ? std::move(group) : dist::Group::single();
  LF_CHECK(s.cfg.batch_size >= s.group->size(), "batch_size: got {}, expected at least one sample per rank ({} ranks)",
           s.cfg.batch_size, s.group->size());
  s.device = torch::Device(s.cfg.device);
  if (s.cfg.tf32 && s.device.is_cuda()) at::globalContext().setFloat32MatmulPrecision("high");
  if (s.cfg.source == "bvh") {
    s.clips = std::make_unique<ClipDataset>(s.cfg.data);
  } else {
    s.ih_train = std::make_unique<data::InterHumanDataset>(s.cfg.interhuman.dataset);
    LF_CHECK(s.ih_train->size() > 0, "interhuman.data_root: {}: no usable motions in split '{}'",
             s.cfg.interhuman.dataset.data_root, s.cfg.interhuman.dataset.split);
    if (s.cfg.val_every > 0) {
      auto vc = s.cfg.interhuman.dataset;
      vc.split = s.cfg.val_split;
      vc.mirror = false;
      vc.speed = {1.0, 1.0};  // validation on the motion as recorded, comparable across recipes
      s.ih_val = std::make_unique<data::InterHumanDataset>(vc);
    }
  }

  torch::manual_seed(static_cast<uint64_t>(s.cfg.seed));  // the initial weights depend on the seed only
  s.net = model::InterGen(s.cfg.model);
  std::string init = s.cfg.resume.empty() ? s.cfg.init_checkpoint : s.cfg.resume;
  if (!init.empty()) {
    try {
      io::load_state_dict(*s.net, io::load_tensor_archive(init), /*strict=*/true);
    } catch (const Error& e) {
      throw Error(fmt::format("{}: checkpoint does not match model config: {}", init, e.what()));
    }
  }
  s.net->to(s.device);
  s.net->train();
  // InterGen freezes the CLIP tower (set_requires_grad False; text_process runs it under no_grad).
  for (auto& item : s.net->named_parameters()) {
    const std::string& name = item.key();
    auto& p = item.value();
    bool frozen = name.rfind("token_embedding.", 0) == 0 || name.rfind("clip_transformer.", 0) == 0 ||
                  name.rfind("ln_final.", 0) == 0 || name == "positional_embedding";
    p.set_requires_grad(!frozen);
    if (!frozen) {
      s.params.push_back(p);
      s.param_names.push_back(name);
    }
  }
  s.opt = std::make_unique<torch::optim::AdamW>(
      s.params, torch::optim::AdamWOptions(s.cfg.optim.lr).weight_decay(s.cfg.optim.weight_decay));
  if (s.cfg.optim.ema_decay > 0)
    for (const auto& p : s.params) s.ema.push_back(p.detach().clone());
  s.schedule = diffusion::make_schedule(s.cfg.diffusion.beta_schedule, s.cfg.diffusion.diffusion_steps);

  // Statistics: a resumed run reuses those beside its checkpoint; else stats_dir; else those embedded
  // in init_checkpoint (a fine-tune keeps the normalisation its weights were trained in); else the data.
  fs::path stats_dir = !s.cfg.resume.empty() ? fs::path(s.cfg.resume).parent_path() : fs::path(s.cfg.stats_dir);
  const std::string& init_ckpt = s.cfg.init_checkpoint;
  if (!s.cfg.resume.empty() || !s.cfg.stats_dir.empty()) {
    s.norm = motion::Normalizer::from_files((stats_dir / "global_mean.npy").string(),
                                            (stats_dir / "global_std.npy").string());
  } else if (auto inherited = init_ckpt.empty() ? std::nullopt
                                                : embedded_normalizer(io::load_tensor_archive_json(init_ckpt), init_ckpt)) {
    s.norm = std::move(*inherited);
  } else {
    auto gen = make_generator(static_cast<uint64_t>(s.cfg.seed) * kSeedStride + kValSeedOffset + 1);
    std::vector<data::InterHumanBatch> batches;
    for (int64_t left = s.cfg.stats_samples; left > 0; left -= s.cfg.batch_size)
      batches.push_back(s.draw_batch(std::min(left, s.cfg.batch_size), gen));
    auto [mean, std] = feature_stats(batches);
    s.norm = motion::Normalizer(mean, std);
  }
  if (!s.cfg.resume.empty()) {
    const auto meta = io::load_tensor_archive_json(s.cfg.resume);
    LF_CHECK(meta.is_object() && meta.contains("format") && meta.at("format").as_string() == kFormat,
             "{}: not a checkpoint written by lf train (no '{}' metadata)", s.cfg.resume, kFormat);
    s.step = meta.at("step").as_int();
    std::string base = s.cfg.resume.substr(0, s.cfg.resume.size() - 3);  // strip ".pt"
    LF_CHECK(fs::exists(base + ".optim.pt"), "{}: optimizer state {}.optim.pt is missing", s.cfg.resume, base);
    torch::load(*s.opt, base + ".optim.pt");
    if (!s.ema.empty()) {
      LF_CHECK(fs::exists(base + ".ema.pt"), "{}: optim.ema_decay > 0 but {}.ema.pt is missing", s.cfg.resume, base);
      auto em = io::load_tensor_archive(base + ".ema.pt");
      std::map<std::string, torch::Tensor> by_name(em.begin(), em.end());
      for (size_t k = 0; k < s.ema.size(); ++k) {
        auto it = by_name.find(s.param_names[k]);
        LF_CHECK(it != by_name.end(), "{}.ema.pt: no tensor '{}'", base, s.param_names[k]);
        s.ema[k] = it->second.to(s.device);
      }
    }
  }
  if (s.group->is_main()) {  // only rank 0 writes
    fs::create_directories(s.cfg.out_dir);
    s.save_stats(s.cfg.out_dir);
  }
  if (s.group->size() > 1) {  // every rank starts from rank 0's weights (like DDP)
    std::vector<torch::Tensor> state;
    for (auto& p : s.net->parameters()) state.push_back(p);
    for (auto& b : s.net->buffers()) state.push_back(b);
    s.group->broadcast(state);
  }

  if (s.cfg.val_every > 0) {
    int64_t n = s.cfg.val_batch > 0 ? s.cfg.val_batch : s.cfg.batch_size;
    LF_CHECK(n >= s.group->size(), "val_batch: got {}, expected at least one sample per rank ({} ranks)", n,
             s.group->size());
    auto v = s.draw(n, static_cast<uint64_t>(s.cfg.seed) * kSeedStride + kValSeedOffset, true);
    s.val_batch = std::move(v.batch);
    s.val_t = v.t.to(s.device);
    s.val_noise = v.noise;
  }
}

Trainer::~Trainer() = default;

int64_t Trainer::step() const { return s_->step; }
model::InterGen& Trainer::model() { return s_->net; }
const motion::Normalizer& Trainer::normalizer() const { return *s_->norm; }
const TrainConfig& Trainer::config() const { return s_->cfg; }

TrainStats Trainer::train_step() {
  auto& s = *s_;
  const double t0 = now_s();
  auto prep = s.next(s.step);
  // Dropout of this step (reproducible on resume), each rank its own.
  torch::manual_seed(s.step_seed(s.draw_step_of(s.step)) + static_cast<uint64_t>(s.group->rank()) * kRankDropoutStride);
  auto& batch = prep.batch;
  const auto& t = prep.t;
  const auto& noise = prep.noise;
  const int64_t B = s.cfg.batch_size;  // the whole batch (this rank holds its shard)
  auto cond = mask_cond(s.encode(batch.texts), s.cfg.cond_drop_prob, prep.keep_u).cond;  // (b, W)

  const double lr = learning_rate(s.cfg.optim, s.step, s.cfg.steps);
  for (auto& g : s.opt->param_groups()) static_cast<torch::optim::AdamWOptions&>(g.options()).lr(lr);
  s.net->train();
  s.opt->zero_grad();
  auto r = s.losses(batch, cond, t.to(s.device), noise);
  r.terms.total.backward();
  dist::all_reduce_gradients(*s.group, s.params, static_cast<int64_t>(s.cfg.grad_bucket_mb * (1 << 20)));
  double max_norm = s.cfg.optim.grad_clip > 0 ? s.cfg.optim.grad_clip : std::numeric_limits<double>::infinity();
  double gnorm = torch::nn::utils::clip_grad_norm_(s.params, max_norm);
  s.opt->step();
  if (!s.ema.empty()) {
    torch::NoGradGuard ng;
    const double d = s.cfg.optim.ema_decay;
    for (size_t i = 0; i < s.ema.size(); ++i) s.ema[i].mul_(d).add_(s.params[i].detach(), 1 - d);
  }
  ++s.step;

  TrainStats st;
  st.step = s.step;
  st.lr = lr;
  const auto named = r.terms.named();
  std::vector<double> shares;  // this rank's share of each term; their sum is the whole batch's
  for (const auto& kv : named) shares.push_back(kv.second.item<double>());
  shares = s.group->all_reduce_sum(shares);
  for (size_t k = 0; k < named.size(); ++k) {
    st.terms.emplace_back(named[k].first, shares[k]);
    if (named[k].first == "total") st.total = shares[k];
  }
  st.grad_norm = gnorm;
  st.samples_per_s = static_cast<double>(B) / std::max(now_s() - t0, 1e-9);
  return st;
}

double Trainer::validation_loss() {
  auto& s = *s_;
  LF_CHECK(s.val_batch.motions.defined(), "validation_loss: val_every is 0, so no validation batch was drawn");
  torch::NoGradGuard ng;
  s.net->eval();
  auto r = s.losses(s.val_batch, s.encode(s.val_batch.texts), s.val_t, s.val_noise);
  s.net->train();
  return s.group->all_reduce_sum({r.terms.total.item<double>()})[0];
}

std::string Trainer::save_checkpoint(const std::string& stem) {
  auto& s = *s_;
  fs::path base = fs::path(s.cfg.out_dir) / stem;
  if (!s.group->is_main()) return base.string() + ".pt";  // only rank 0 writes
  auto meta = io::Json::object();
  meta.set("format", io::Json(std::string(kFormat)));
  meta.set("step", io::Json(s.step));
  meta.set("model_config", io::Json(io::to_yaml(s.cfg.model)));
  meta.set("ema", io::Json(!s.ema.empty()));
  for (const auto& [k, v] : s.extra_meta) meta.set(k, v);
  if (s.cfg.tokenizer == "words") meta.set(kMetaNormalizer, normalizer_json(*s.norm));
  std::string model_path = base.string() + ".pt";
  io::save_tensor_archive(model_path, io::module_state(*s.net), meta.dump());
  torch::save(*s.opt, base.string() + ".optim.pt");
  if (!s.ema.empty()) {
    std::map<std::string, torch::Tensor> ema_by_name;
    for (size_t k = 0; k < s.ema.size(); ++k) ema_by_name[s.param_names[k]] = s.ema[k];
    io::TensorMap em = io::module_state(*s.net);
    for (auto& [name, t] : em)
      if (auto it = ema_by_name.find(name); it != ema_by_name.end()) t = it->second;
    io::save_tensor_archive(base.string() + ".ema.pt", em, meta.dump());
  }
  return model_path;
}

void Trainer::set_checkpoint_meta(const std::string& key, io::Json value) {
  for (auto& kv : s_->extra_meta)
    if (kv.first == key) {
      kv.second = std::move(value);
      return;
    }
  s_->extra_meta.emplace_back(key, std::move(value));
}

TrainResult Trainer::run(const StepCallback& cb) {
  auto& s = *s_;
  TrainResult res;
  res.first_step = s.step;
  const double start = now_s();
  fs::path csv_path = fs::path(s.cfg.out_dir) / "train_log.csv";
  const bool main = s.group->is_main();  // only rank 0 logs
  const bool fresh = s.step == 0 || !fs::exists(csv_path);
  std::ofstream csv;
  if (main) {
    csv.open(csv_path, fresh ? std::ios::trunc : std::ios::app);
    LF_CHECK(csv.good(), "{}: cannot write the training log", csv_path.string());
  }
  std::vector<std::string> keys;
  for (const auto& kv : LossTerms{}.named()) keys.push_back(kv.first);
  if (fresh && main) {
    csv << "step,lr";
    for (const auto& k : keys) csv << "," << k;
    csv << ",grad_norm,val_total,samples_per_s,elapsed_s\n";
  }
  while (s.step < s.cfg.steps) {
    TrainStats st = train_step();
    st.elapsed_s = now_s() - start;
    if (s.cfg.val_every > 0 && (st.step % s.cfg.val_every == 0 || st.step == s.cfg.steps)) {
      st.validated = true;
      st.val_total = validation_loss();
      res.val_losses.emplace_back(st.step, st.val_total);
    }
    if (s.cfg.checkpoint_every > 0 && st.step % s.cfg.checkpoint_every == 0)
      st.checkpoint = save_checkpoint(fmt::format("ckpt_{}", st.step));
    res.losses.push_back(st.total);
    if (main && (st.step % s.cfg.log_every == 0 || st.validated || st.step == s.cfg.steps)) {
      csv << st.step << "," << fmt::format("{:.6g}", st.lr);
      for (const auto& kv : st.terms) csv << "," << fmt::format("{:.8g}", kv.second);
      csv << "," << fmt::format("{:.6g}", st.grad_norm) << ","
          << (st.validated ? fmt::format("{:.8g}", st.val_total) : std::string()) << ","
          << fmt::format("{:.4g}", st.samples_per_s) << "," << fmt::format("{:.3f}", st.elapsed_s) << "\n";
      csv.flush();
    }
    // Stop votes; with several ranks any rank's vote stops them all at this same step.
    std::vector<double> stop = {stop_requested() ? 1.0 : 0.0, 0.0,
                                s.cfg.time_limit_s > 0 && st.elapsed_s >= s.cfg.time_limit_s ? 1.0 : 0.0};
    if (stop[0] == 0 && cb && !cb(st)) stop[1] = 1;
    stop = s.group->all_reduce_sum(stop);
    if (stop[0] > 0) {  // a resumable checkpoint of this step, not "final"
      res.interrupted = true;
      res.final_checkpoint = st.checkpoint;
      break;
    }
    if (stop[1] > 0) break;
    if (stop[2] > 0) {
      res.stopped_by_time_limit = true;
      break;
    }
  }
  if (!res.interrupted) res.final_checkpoint = save_checkpoint("final");
  else if (res.final_checkpoint.empty()) res.final_checkpoint = save_checkpoint(fmt::format("ckpt_{}", s.step));
  res.last_step = s.step;
  res.seconds = now_s() - start;
  return res;
}

}  // namespace lf::train
