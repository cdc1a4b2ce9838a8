// lf::train Trainer on a tiny dataset the test writes (real CMU two-person joints, cut short):
// the loss falls on a fixed batch, checkpoint + resume continues exactly like an uninterrupted
// run, checkpoints load back strictly, bad config keys are errors; plus the learning-rate
// schedule, the data statistics and the solo-clip mirrored partner.
#include <torch/torch.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include "lf/core/error.h"
#include "lf/core/interrupt.h"
#include "lf/core/random.h"
#include "lf/io/checkpoint.h"
#include "lf/io/npy.h"
#include "lf/io/yaml_config.h"
#include "lf/motion/features.h"
#include "lf/motion/rotation.h"
#include "lf/motion/skeleton.h"
#include "lf/text/tokenizer.h"
#include "lf/train/trainer.h"
#include "tests/support/testing.h"

namespace {

namespace tr = lf::train;
namespace fs = std::filesystem;

const char* kPair = "data/two_person/cmu_18_01_19_01_walk_shake_hands/derived_smpl22_approx/";

lf::model::ModelConfig micro_model() {
  lf::model::ModelConfig m;
  m.num_layers = 1;
  m.num_heads = 2;
  m.latent_dim = 32;
  m.ff_size = 64;
  m.clip_width = 32;
  m.clip_layers = 1;
  m.clip_heads = 2;
  m.text_enc_layers = 1;
  m.text_enc_heads = 2;
  m.text_enc_ff_size = 64;
  return m;
}

tr::TokenizeFn tokenizer() {
  auto tok = std::make_shared<lf::text::ClipTokenizer>(
      lf::text::ClipTokenizer::from_file(lf::test::shared_path("data/clip/bpe_simple_vocab_16e6.txt.gz")));
  return [tok](const std::vector<std::string>& t) { return tok->tokenize(t, 77, true); };
}

/// A dataset of two clips written into `dir`: the real pair (frames 0:40) and a solo clip (person 1,
/// frames 30:70) that the loader pairs with its mirrored copy.
tr::TrainConfig tiny_config(const lf::test::TempDir& dir, const std::string& out) {
  auto p1 = lf::io::read_npy(lf::test::shared_path(std::string(kPair) + "person1_18_01.npy"));  // (76, 22, 3)
  auto p2 = lf::io::read_npy(lf::test::shared_path(std::string(kPair) + "person2_19_01.npy"));
  lf::io::write_npy(dir.file("a1.npy"), p1.slice(0, 0, 40).contiguous());
  lf::io::write_npy(dir.file("a2.npy"), p2.slice(0, 0, 40).contiguous());
  lf::io::write_npy(dir.file("solo.npy"), p1.slice(0, 30, 70).contiguous());
  tr::TrainConfig c;
  c.data.clips = {dir.file("a1.npy") + "+" + dir.file("a2.npy"), dir.file("solo.npy")};
  c.data.captions = {"two people walk towards each other and shake hands | they meet and shake hands",
                     "a person walks towards a mirror image of themselves"};
  c.data.crop_min = 16;
  c.data.crop_max = 24;
  c.model = micro_model();
  c.batch_size = 4;
  c.steps = 30;
  c.optim.lr = 2e-3;
  c.optim.warmup_steps = 0;
  c.optim.cosine = false;
  c.stats_samples = 16;
  c.out_dir = dir.file(out);
  return c;
}

TEST(Trainer, LossFallsOnAFixedBatch) {
  lf::test::TempDir dir;
  auto c = tiny_config(dir, "run");
  c.overfit_batch = true;
  tr::Trainer t(c, tokenizer());
  auto res = t.run();
  ASSERT_EQ(res.losses.size(), 30u);
  double first = (res.losses[0] + res.losses[1] + res.losses[2]) / 3;
  double last = (res.losses[27] + res.losses[28] + res.losses[29]) / 3;
  std::printf("[ train    ] fixed batch: loss %.4g -> %.4g over 30 steps\n", first, last);
  EXPECT_LT(last, 0.5 * first);
  EXPECT_TRUE(fs::exists(res.final_checkpoint));
  EXPECT_TRUE(fs::exists(c.out_dir + "/train_log.csv"));
}

TEST(Trainer, ResumeContinuesExactlyLikeAnUninterruptedRun) {
  lf::test::TempDir dir;
  auto a = tiny_config(dir, "a");
  a.steps = 6;
  a.checkpoint_every = 3;
  a.optim.ema_decay = 0.9;
  a.val_every = 3;
  tr::Trainer ta(a, tokenizer());
  auto ra = ta.run();
  ASSERT_EQ(ra.losses.size(), 6u);
  ASSERT_EQ(ra.val_losses.size(), 2u);

  auto b = a;
  b.out_dir = dir.file("b");
  b.resume = a.out_dir + "/ckpt_3.pt";
  tr::Trainer tb(b, tokenizer());
  EXPECT_EQ(tb.step(), 3);
  auto rb = tb.run();
  ASSERT_EQ(rb.losses.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    std::printf("[ train    ] step %zu: uninterrupted %.9g resumed %.9g\n", i + 4, ra.losses[i + 3], rb.losses[i]);
    EXPECT_NEAR(rb.losses[i], ra.losses[i + 3], 1e-6 * std::abs(ra.losses[i + 3]));
  }
  EXPECT_NEAR(rb.val_losses.back().second, ra.val_losses.back().second, 1e-6 * ra.val_losses.back().second);
  // The final weights agree too, and every checkpoint loads strictly into a fresh model.
  auto fa = lf::io::load_tensor_archive(ra.final_checkpoint), fb = lf::io::load_tensor_archive(rb.final_checkpoint);
  ASSERT_EQ(fa.size(), fb.size());
  for (size_t i = 0; i < fa.size(); ++i) EXPECT_TRUE(torch::allclose(fa[i].second, fb[i].second, 1e-6, 1e-7)) << fa[i].first;
  lf::model::InterGen fresh(micro_model());
  EXPECT_TRUE(lf::io::load_state_dict(*fresh, fa, true).ok());
  EXPECT_TRUE(lf::io::load_state_dict(*fresh, lf::io::load_tensor_archive(a.out_dir + "/final.ema.pt"), true).ok());
  // Statistics are written next to the checkpoints and reused on resume.
  EXPECT_TRUE(torch::equal(lf::io::read_npy(a.out_dir + "/global_std.npy"), tb.normalizer().std()));
}

TEST(Trainer, AStopRequestKeepsAResumableCheckpointAndTheResumeMatchesAnUninterruptedRun) {
  lf::test::TempDir dir;
  auto a = tiny_config(dir, "a");
  a.steps = 6;
  tr::Trainer ta(a, tokenizer());
  auto ra = ta.run();  // uninterrupted reference

  auto b = a;
  b.out_dir = dir.file("b");
  tr::Trainer tb(b, tokenizer());
  lf::clear_stop();
  auto rb = tb.run([](const tr::TrainStats& st) {
    if (st.step == 2) lf::request_stop();  // what SIGINT/SIGTERM do in lf train
    return true;
  });
  lf::clear_stop();
  EXPECT_TRUE(rb.interrupted);
  EXPECT_EQ(rb.last_step, 3);  // the step after the request finished, then the loop stopped
  EXPECT_EQ(rb.final_checkpoint, b.out_dir + "/ckpt_3.pt");
  EXPECT_TRUE(fs::exists(b.out_dir + "/ckpt_3.pt"));
  EXPECT_FALSE(fs::exists(b.out_dir + "/final.pt"));  // an interrupted run is not "final"
  auto c = b;
  c.resume = rb.final_checkpoint;
  tr::Trainer tc(c, tokenizer());
  auto rc = tc.run();
  EXPECT_FALSE(rc.interrupted);
  ASSERT_EQ(rc.losses.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(rc.losses[i], ra.losses[i + 3], 1e-6 * std::abs(ra.losses[i + 3]));
}

TEST(Trainer, FineTuneStartsFromTheGivenWeightsAndFrozenClipStaysFixed) {
  lf::test::TempDir dir;
  auto a = tiny_config(dir, "a");
  a.steps = 2;
  tr::Trainer ta(a, tokenizer());
  auto ra = ta.run();
  auto b = tiny_config(dir, "b");
  b.steps = 1;
  b.init_checkpoint = ra.final_checkpoint;
  tr::Trainer tb(b, tokenizer());
  auto before = lf::io::load_tensor_archive(ra.final_checkpoint);
  auto rb = tb.run();
  auto after = lf::io::load_tensor_archive(rb.final_checkpoint);
  ASSERT_EQ(before.size(), after.size());
  int changed = 0;
  for (size_t i = 0; i < before.size(); ++i) {
    bool same = torch::equal(before[i].second, after[i].second);
    const auto& name = before[i].first;
    if (name.rfind("clip_transformer.", 0) == 0 || name.rfind("token_embedding.", 0) == 0 ||
        name.rfind("ln_final.", 0) == 0 || name == "positional_embedding") {
      EXPECT_TRUE(same) << name << " is frozen in InterGen but changed";
    }
    changed += same ? 0 : 1;
  }
  EXPECT_GT(changed, 10);
  b.init_checkpoint = dir.file("missing.pt");
  EXPECT_THROW(tr::Trainer(b, tokenizer()), lf::Error);
}

// The step-1 terms of two runs that differ only in loss weights: the network, batch, t and noise are
// the same, so each weighted term scales by its weight's ratio and the total is their sum.
TEST(Trainer, LossWeightsScaleTheirTermsAndTheTotal) {
  lf::test::TempDir dir;
  auto first_terms = [&](const std::string& out, const std::vector<std::string>& sets) {
    auto c = tiny_config(dir, out);
    c.steps = 1;
    lf::io::apply_overrides(c, sets);
    std::map<std::string, double> terms;
    double total = 0;
    tr::Trainer(c, tokenizer()).run([&](const tr::TrainStats& st) {
      for (const auto& [k, v] : st.terms) terms[k] = v;
      total = st.total;
      return true;
    });
    return std::make_pair(terms, total);
  };
  auto [base, base_total] = first_terms("base", {});
  auto [w, w_total] = first_terms("w", {"loss.vel=60", "loss.bl=0", "loss.dm=6", "loss.fc=300"});
  ASSERT_GT(base["VEL_A"], 0);
  EXPECT_NEAR(w["VEL_A"], 2 * base["VEL_A"], 1e-5 * base["VEL_A"]);
  EXPECT_NEAR(w["VEL_B"], 2 * base["VEL_B"], 1e-5 * base["VEL_B"]);
  EXPECT_EQ(w["BL_A"], 0);
  EXPECT_GT(base["BL_A"], 0);
  EXPECT_NEAR(w["DM"], 2 * base["DM"], 1e-5 * base["DM"] + 1e-12);
  EXPECT_NEAR(w["FC_A"], 10 * base["FC_A"], 1e-5 * base["FC_A"] + 1e-12);
  EXPECT_NEAR(w["simple"], base["simple"], 1e-6 * base["simple"]);
  const double parts = w["A"] + w["B"] + w["inter_total"];
  EXPECT_NEAR(w_total, parts, 1e-5 * parts);
  EXPECT_GT(w_total, base_total);
  tr::TrainConfig bad;
  EXPECT_THROW(lf::io::apply_overrides(bad, {"loss.fc=-1"}), lf::Error);
}

// A fine-tune from an archive that embeds its statistics (tokenizer: words) normalises with them,
// not with statistics of its own data; from an archive without them it computes its own.
TEST(Trainer, FineTuneKeepsTheStatisticsItsArchiveEmbeds) {
  lf::test::TempDir dir;
  auto a = tiny_config(dir, "a");
  a.steps = 1;
  a.tokenizer = "words";  // what embeds the statistics; the test's token ids come from CLIP's BPE either way
  tr::Trainer ta(a, tokenizer());
  auto ra = ta.run();
  auto b = tiny_config(dir, "b");
  b.steps = 1;
  b.stats_samples = 5;  // would give other statistics if computed
  b.seed = 3;
  b.init_checkpoint = ra.final_checkpoint;
  tr::Trainer tb(b, tokenizer());
  EXPECT_TRUE(torch::equal(tb.normalizer().mean(), ta.normalizer().mean()));
  EXPECT_TRUE(torch::equal(tb.normalizer().std(), ta.normalizer().std()));
  auto c = tiny_config(dir, "c");
  c.steps = 1;
  c.tokenizer = "clip";  // no embedded statistics
  auto rc = tr::Trainer(c, tokenizer()).run();
  b.init_checkpoint = rc.final_checkpoint;
  b.out_dir = dir.file("b2");
  tr::Trainer tb2(b, tokenizer());
  EXPECT_FALSE(torch::equal(tb2.normalizer().mean(), ta.normalizer().mean()));
}

TEST(TrainConfig, BadKeysTypesAndCombinationsAreErrors) {
  tr::TrainConfig c;
  auto expect_error = [&](const std::string& yaml, const std::string& needle) {
    tr::TrainConfig x;
    try {
      lf::io::load_config_string(yaml, "t.yaml", x);
      ADD_FAILURE() << "no error for: " << yaml;
    } catch (const lf::Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("steps: 10\nbogus_key: 1\n", "bogus_key");
  expect_error("optim:\n  lr: -1\n", "optim.lr");
  expect_error("source: mocap\n", "source");
  expect_error("data:\n  clips: [a.npy]\n  captions: []\n", "data.captions");
  expect_error("data:\n  clips: [a.npy]\n  captions: [x]\ninit_checkpoint: a.pt\nresume: b.pt\n", "exclusive");
  lf::io::load_config_string("data:\n  clips: [a.npy]\n  captions: [x]\nsteps: 5\n", "t.yaml", c);
  EXPECT_EQ(c.steps, 5);
}

TEST(TrainSchedule, WarmupThenCosine) {
  tr::OptimConfig o;
  o.lr = 1e-3;
  o.warmup_steps = 10;
  EXPECT_NEAR(tr::learning_rate(o, 0, 100), 1e-4, 1e-12);  // (0+1)/10 of a factor ~1
  EXPECT_NEAR(tr::learning_rate(o, 9, 100), 1e-3 * 0.5 * (1 + std::cos(M_PI * 9 / 100)), 1e-12);
  EXPECT_NEAR(tr::learning_rate(o, 50, 100), 0.5e-3, 1e-12);
  o.cosine = false;
  o.warmup_steps = 0;
  EXPECT_DOUBLE_EQ(tr::learning_rate(o, 77, 100), 1e-3);
}

TEST(TrainData, FeatureStatsUseOnlyValidFrames) {
  lf::data::InterHumanBatch b;
  b.motions = torch::zeros({1, 3, 524});
  b.motions.slice(1, 0, 2).fill_(2.0);
  b.motions.slice(1, 2, 3).fill_(100.0);  // padding: must not count
  b.mask = torch::tensor({1.f, 1.f, 0.f}).view({1, 3});
  auto [mean, std] = tr::feature_stats({b}, 0.5);
  EXPECT_TRUE(torch::allclose(mean, torch::full({262}, 2.0f)));
  EXPECT_TRUE(torch::allclose(std, torch::full({262}, 0.5f)));  // zero variance floored
}

TEST(TrainData, MirroredPartnerFacesThePersonAtTheGivenDistance) {
  auto p1 = lf::io::read_npy(lf::test::shared_path(std::string(kPair) + "person1_18_01.npy"));  // (76, 22, 3)
  auto p2 = tr::mirrored_partner(p1, 1.6);
  auto r1 = p1[0][0], r2 = p2[0][0];
  auto d = (r1 - r2).index({torch::tensor({0, 2})}).norm().item<double>();
  EXPECT_NEAR(d, 1.6, 1e-5);  // the root is reflected across the plane 0.8 m in front of it
  // Facing directions are opposite: each faces the other.
  auto facing = [](const torch::Tensor& j) {
    auto a = j[0][lf::motion::kRightHip] - j[0][lf::motion::kLeftHip];
    auto f = torch::stack({a[2], torch::zeros_like(a[0]), -a[0]});
    return f / f.norm();
  };
  EXPECT_LT((facing(p1) + facing(p2)).norm().item<double>(), 1e-5);
  // Bone lengths are preserved (a valid skeleton, not a handedness-flipped one).
  for (const auto& [i, j] : lf::motion::bones())
    EXPECT_NEAR((p1[5][i] - p1[5][j]).norm().item<double>(),
                (p2[5][lf::motion::mirror_joint(i)] - p2[5][lf::motion::mirror_joint(j)]).norm().item<double>(), 1e-5);
}

}  // namespace

namespace {

TEST(TrainConfigFiles, TinyCmuParsesAndItsClipsLoad) {
  lf::train::TrainConfig c;
  lf::io::load_config(lf::test::source_path("configs/train/tiny_cmu.yaml"), c);
  ASSERT_EQ(c.data.clips.size(), 2u);
  lf::train::ClipDataset ds(c.data);
  EXPECT_EQ(ds.size(), 2);
  EXPECT_EQ(ds.clip_frames(0), 76);   // CMU 18_01/19_01: 304 frames at 120 fps, T-pose dropped -> 30 fps
  EXPECT_EQ(ds.clip_frames(1), 360);  // AIST++: 720 frames at 60 fps
  auto gen = lf::make_generator(1);
  auto b = ds.sample_batch(4, gen);
  EXPECT_EQ(b.motions.sizes(), (std::vector<int64_t>{4, c.data.crop_max - 1, 524}));
  EXPECT_TRUE(torch::isfinite(b.motions).all().item<bool>());
  for (int64_t i = 0; i < 4; ++i) {
    int64_t len = b.lengths[i].item<int64_t>();
    EXPECT_GE(len, c.data.crop_min - 1);
    EXPECT_LE(len, c.data.crop_max - 1);
  }
}

}  // namespace
