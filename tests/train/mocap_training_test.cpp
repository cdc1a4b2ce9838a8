// tests/train/mocap_training_test.cpp — lf train on the real mocap set (lf dataset's InterHuman
// layout, built here from the SBU archive and a few Bandai-Namco clips): the loss falls within a few
// steps, batches prepared ahead by data workers are the very batches of the serial loop, and the
// RO term stays finite with zero-padded frames.
#include <torch/torch.h>

#include <filesystem>
#include <memory>

#include "lf/data/mocap_set.h"
#include "lf/motion/normalizer.h"
#include "lf/text/word_tokenizer.h"
#include "lf/train/losses.h"
#include "lf/train/trainer.h"
#include "tests/support/testing.h"

namespace {

namespace tr = lf::train;
namespace fs = std::filesystem;
using lf::test::shared_path;
using lf::test::source_path;

/// SBU's 282 real pairs plus four Bandai-Namco clips paired twice each, written into `dir`.
std::string small_mocap_set(const lf::test::TempDir& dir) {
  const auto src = fs::path(shared_path("data/single_person/bandai_namco/dataset-2"));
  const auto bn = fs::path(dir.path()) / "bn";
  fs::create_directories(bn);
  for (const char* f : {"content_label.txt", "style_label.txt"}) fs::copy_file(src / f, bn / f);
  for (const char* stem : {"walk_normal_001", "walk_active_001", "run_normal_001", "run_active_001"})
    for (const char* ext : {".bvh.gz", ".json"})
      fs::copy_file(src / (std::string("dataset-2_") + stem + ext), bn / (std::string("dataset-2_") + stem + ext));
  lf::data::MocapSetConfig m;
  m.bandai_namco.folders = {bn.string()};
  m.bandai_namco.joint_map = source_path("configs/data/bandai_namco_smpl22.yaml");
  m.bandai_namco.partners = 2;
  m.sbu.archive = shared_path("data/two_person/sbu_kinect_interaction/sbu_skeleton_pos.tar.gz");
  m.sbu.joint_map = source_path("configs/data/sbu_smpl22.yaml");
  const auto out = dir.file("set");
  lf::data::build_mocap_set(m, out);
  return out;
}

tr::TrainConfig config(const std::string& root, const std::string& out) {
  tr::TrainConfig c;
  c.source = "interhuman";
  c.interhuman.dataset.data_root = root;
  c.interhuman.dataset.max_length = 48;
  c.interhuman.dataset.min_length = 16;
  c.model.num_layers = 1;
  c.model.num_heads = 2;
  c.model.latent_dim = 32;
  c.model.ff_size = 64;
  c.model.clip_width = 32;
  c.model.clip_layers = 1;
  c.model.clip_heads = 2;
  c.model.text_enc_layers = 1;
  c.model.text_enc_heads = 2;
  c.model.text_enc_ff_size = 64;
  c.model.clip_vocab_size = 256;
  c.tokenizer = "words";
  c.batch_size = 8;
  c.steps = 40;
  c.optim.lr = 2e-3;
  c.optim.warmup_steps = 0;
  c.optim.cosine = false;
  c.stats_samples = 64;
  c.out_dir = out;
  return c;
}

tr::TokenizeFn words(const std::string& root) {
  lf::data::InterHumanConfig ih;
  ih.data_root = root;
  std::vector<std::string> caps;
  const lf::data::InterHumanDataset ds(ih);
  for (const auto& e : ds.entries()) caps.insert(caps.end(), e.texts.begin(), e.texts.end());
  auto w = std::make_shared<lf::text::WordTokenizer>(lf::text::WordTokenizer::build(caps, 256));
  return [w](const std::vector<std::string>& t) { return w->tokenize(t, 77, true); };
}

double mean(const std::vector<double>& v, size_t from, size_t to) {
  double s = 0;
  for (size_t i = from; i < to; ++i) s += v[i];
  return s / static_cast<double>(to - from);
}

TEST(MocapTraining, LossFallsOnTheRealSetAndWorkersDrawTheSameBatches) {
  lf::test::TempDir dir;
  const auto root = small_mocap_set(dir);
  auto c = config(root, dir.file("run"));
  tr::Trainer t(c, words(root));
  auto res = t.run();
  ASSERT_EQ(res.losses.size(), 40u);
  for (double l : res.losses) ASSERT_TRUE(std::isfinite(l));
  const double first = mean(res.losses, 0, 5), last = mean(res.losses, 35, 40);
  std::printf("[ train    ] real mocap set: loss %.4g (steps 1-5) -> %.4g (steps 36-40)\n", first, last);
  EXPECT_LT(last, 0.5 * first);
  // The same 6 steps with two workers preparing batches ahead: the same losses, bit for bit.
  auto a = config(root, dir.file("serial"));
  a.steps = 6;
  auto b = a;
  b.out_dir = dir.file("workers");
  b.data_workers = 2;
  auto ra = tr::Trainer(a, words(root)).run(), rb = tr::Trainer(b, words(root)).run();
  ASSERT_EQ(ra.losses.size(), rb.losses.size());
  for (size_t i = 0; i < ra.losses.size(); ++i) EXPECT_EQ(ra.losses[i], rb.losses[i]) << "step " << i + 1;
}

TEST(MocapTraining, RelativeOrientationIgnoresZeroPaddedFrames) {
  // Real joints in the first 10 frames, zero padding after them (an InterHuman batch item).
  torch::manual_seed(0);
  auto pose = torch::randn({1, 1, 2, 22, 3}, torch::kFloat64) * 0.3;
  auto tgt = torch::zeros({1, 16, 2, 22, 3}, torch::kFloat64);
  tgt.slice(1, 0, 10).copy_(pose.expand({1, 10, 2, 22, 3}) + 0.01 * torch::randn({1, 10, 2, 22, 3}, torch::kFloat64));
  auto pred = (tgt + 0.05 * torch::randn_like(tgt)).requires_grad_(true);
  auto mask = torch::zeros({1, 16}, torch::kFloat64);
  mask.slice(1, 0, 10).fill_(1);
  auto tmask = torch::ones({1}, torch::kFloat64);
  auto ro = tr::relative_orientation_loss(pred, tgt, mask, tmask);
  ASSERT_TRUE(std::isfinite(ro.item<double>()));
  ro.backward();
  EXPECT_TRUE(torch::isfinite(pred.grad()).all().item<bool>());
  // Equal to the loss over the valid frames alone.
  auto valid = tr::relative_orientation_loss(pred.detach().slice(1, 0, 10), tgt.slice(1, 0, 10), mask.slice(1, 0, 10), tmask);
  EXPECT_NEAR(ro.item<double>(), valid.item<double>(), 1e-12);
  EXPECT_GT(valid.item<double>(), 0);
}

}  // namespace
