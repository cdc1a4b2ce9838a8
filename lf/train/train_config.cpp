// lf/train/train_config.cpp — the training configs' field lists and checks (OptimConfig,
// LossWeightsConfig, TrainConfig; trainer.h), the learning-rate schedule they describe and the
// statistics an archive's metadata carries (written and read).
#include "lf/train/trainer.h"

#include <torch/version.h>

#include <algorithm>
#include <cmath>

#include "lf/core/constants.h"
#include "lf/core/error.h"
#include "lf/motion/features.h"
#include "lf/train/amp.h"

namespace lf::train {

void OptimConfig::visit_fields(lf::FieldVisitor& v) {
  v.field("lr", lr, {"AdamW peak learning rate", lf::Range{0, 1}});
  v.field("weight_decay", weight_decay, {"AdamW weight decay", lf::Range{0, 1}});
  v.field("warmup_steps", warmup_steps, {"linear warm-up steps (0 = none)", lf::Range{0, {}}});
  v.field("cosine", cosine, {"cosine decay of the learning rate over `steps`"});
  v.field("grad_clip", grad_clip, {"gradient-norm clipping (0 = off)", lf::Range{0, {}}});
  v.field("ema_decay", ema_decay, {"EMA decay of the weights (0 = off)", lf::Range{0, 0.999999}});
}

void LossWeightsConfig::visit_fields(lf::FieldVisitor& v) {
  const lf::Range nonneg{0, {}};
  v.field("simple", w.simple, {"weight of the x0 MSE in normalised space", nonneg});
  v.field("dm", w.dm, {"weight of the two-person distance map (DM)", nonneg});
  v.field("ja", w.ja, {"weight of the joint affinity (JA)", nonneg});
  v.field("ro", w.ro, {"weight of the relative orientation (RO)", nonneg});
  v.field("vel", w.vel, {"weight of the joint velocities (VEL_A, VEL_B)", nonneg});
  v.field("bl", w.bl, {"weight of the bone lengths (BL_A, BL_B)", nonneg});
  v.field("fc", w.fc, {"weight of the foot contact term (FC_A, FC_B): squared foot velocity where the prediction "
                       "(or, with fc_target_contacts, the target) has the foot down", nonneg});
  v.field("fc_target_contacts", w.fc_target_contacts,
          {"FC penalises the predicted feet where the TARGET's feet are down (the ground truth's contacts), "
           "not where the prediction's are (InterGen): standing still no longer lowers the term"});
  v.field("pen", w.pen, {"weight of the two-person overlap term (PEN, lf's): the predicted bodies' squared capsule "
                         "overlap in frames where the target's bodies are apart (0 = off, InterGen's objective)", nonneg});
}

void TrainConfig::visit_fields(lf::FieldVisitor& v) {
  v.field("source", source, {"training data", {}, {"bvh", "interhuman"}});
  v.group("data", data, "mocap clips (source: bvh)");
  v.group("interhuman", interhuman, "InterHuman dataset (source: interhuman)");
  v.field("val_split", val_split, {"interhuman: split of the validation batch"});
  v.group("model", model, "network sizes (lf::model::ModelConfig)");
  v.group("diffusion", diffusion, "diffusion process (training uses diffusion_steps and beta_schedule)");
  v.group("optim", optim, "optimiser and learning-rate schedule");
  v.group("loss", loss, "weights of the objective's terms (docs/training.md; default: InterGen's)");
  v.field("t_bar", t_bar, {"geometric losses only for t <= t_bar (InterGen T_BAR)", lf::Range{0, {}}});
  v.field("cond_drop_prob", cond_drop_prob, {"text dropout for classifier-free guidance", lf::Range{0, 1}});
  v.field("batch_size", batch_size, {"samples per step", lf::Range{1, 1 << 16}});
  v.field("data_workers", data_workers, {"threads preparing the next steps' batches ahead of the step (0 = none); "
                                         "the batches are the same either way", lf::Range{0, 64}});
  v.field("steps", steps, {"total optimisation steps", lf::Range{1, {}}});
  v.field("time_limit_s", time_limit_s, {"stop after this many seconds of training, still writing the final checkpoint "
                                         "(the learning-rate schedule stays that of `steps`; 0 = no limit)", lf::Range{0, {}}});
  v.field("seed", seed, {"seed of every random draw", lf::Range{0, {}}});
  v.field("device", device, {"cpu, cuda or cuda:N"});
  v.field("amp", amp, {"CUDA bf16 autocast of the network (libtorch >= 2)"});
  v.field("tf32", tf32, {"CUDA: let float32 matrix products use TF32 tensor cores (10-bit mantissa inputs)"});
  v.field("out_dir", out_dir, {"checkpoints, statistics and train_log.csv go here"});
  v.field("checkpoint_every", checkpoint_every, {"checkpoint every N steps (0 = only the final one)", lf::Range{0, {}}});
  v.field("val_every", val_every, {"validation loss every N steps (0 = off)", lf::Range{0, {}}});
  v.field("val_batch", val_batch, {"validation batch size (0 = batch_size)", lf::Range{0, 1 << 16}});
  v.field("log_every", log_every, {"CSV row every N steps", lf::Range{1, {}}});
  v.field("init_checkpoint", init_checkpoint, {"fine-tune from this converted InterGen / lf archive"});
  v.field("resume", resume, {"continue from a ckpt_<step>.pt of an earlier run (its .optim.pt beside it)"});
  v.field("stats_dir", stats_dir, {"folder with global_mean.npy / global_std.npy; empty = the statistics embedded in "
                                   "init_checkpoint if it has them, else computed from the data"});
  v.field("stats_samples", stats_samples, {"samples drawn to compute the statistics", lf::Range{1, {}}});
  v.field("vocab", vocab, {"CLIP BPE vocabulary (bpe_simple_vocab_16e6.txt.gz)"});
  v.field("tokenizer", tokenizer,
          {"clip: CLIP BPE file `vocab`; words: a word vocabulary of the captions, embedded with the statistics in "
           "every checkpoint", {}, {"clip", "words"}});
  v.field("overfit_batch", overfit_batch, {"debugging: reuse step 1's batch, t and noise every step"});
  v.field("grad_bucket_mb", grad_bucket_mb, {"data parallel (WORLD_SIZE > 1): gradients are summed over the ranks in "
                                             "buckets of this many MiB (DDP's bucket_cap_mb)", lf::Range{0.001, 4096}});
}

void TrainConfig::validate() const {
  LF_CHECK(source != "bvh" || !data.clips.empty(), "data.clips: source 'bvh' needs at least one clip");
  if (source == "interhuman") interhuman.dataset.validate();
  LF_CHECK(init_checkpoint.empty() || resume.empty(), "init_checkpoint and resume are exclusive (got both)");
  LF_CHECK(device == "cpu" || device.rfind("cuda", 0) == 0, "device: got '{}', expected cpu, cuda or cuda:N", device);
  LF_CHECK(!amp || amp_supported(), "amp: this libtorch ({}) has no C++ autocast; set amp: false", TORCH_VERSION);
  LF_CHECK(!amp || device != "cpu", "amp: autocast is for CUDA; set amp: false on device cpu");
}

double learning_rate(const OptimConfig& o, int64_t s, int64_t steps) {
  double f = o.cosine ? 0.5 * (1 + std::cos(kPi * static_cast<double>(s) / static_cast<double>(steps))) : 1.0;
  if (o.warmup_steps > 0) f *= std::min(1.0, static_cast<double>(s + 1) / static_cast<double>(o.warmup_steps));
  return o.lr * f;
}

io::Json normalizer_json(const motion::Normalizer& norm) {
  auto stats = io::Json::object();
  for (const auto& [name, t] : {std::make_pair("mean", norm.mean()), std::make_pair("std", norm.std())}) {
    auto arr = io::Json::array();
    auto c = t.to(torch::kCPU).to(torch::kFloat64).contiguous();  // (262,)
    for (int64_t i = 0; i < c.numel(); ++i) arr.push_back(io::Json(c.data_ptr<double>()[i]));
    stats.set(name, arr);
  }
  return stats;
}

std::optional<motion::Normalizer> embedded_normalizer(const io::Json& meta, const std::string& source) {
  if (!meta.is_object() || !meta.contains(kMetaNormalizer)) return std::nullopt;
  const auto& j = meta.at(kMetaNormalizer);
  auto vec = [&](const char* key) {
    LF_CHECK(j.is_object() && j.contains(key) && j.at(key).is_array(), "{}: meta '{}' has no '{}' array", source,
             kMetaNormalizer, key);
    const auto& a = j.at(key).as_array();
    LF_CHECK(static_cast<int64_t>(a.size()) == motion::kFeatDim, "{}: meta '{}.{}' has {} values, expected {}",
             source, kMetaNormalizer, key, a.size(), motion::kFeatDim);
    std::vector<float> v;
    for (const auto& x : a) v.push_back(static_cast<float>(x.as_number()));
    return torch::tensor(v, torch::kFloat32);  // (262,)
  };
  return motion::Normalizer(vec("mean"), vec("std"));
}

}  // namespace lf::train
