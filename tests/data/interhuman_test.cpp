// tests/data/interhuman_test.cpp — the InterHuman reader on a small dataset in the released layout,
// built in a TempDir from the real CMU two-person clip (derived SMPL-22 npy and the BVH itself):
// split / ignore list / mirror bookkeeping, column selection, agreement with process_person +
// relative/rigid transform, cropping, padding, mask, seeded reproducibility, and input errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "lf/core/error.h"
#include "lf/core/random.h"
#include "lf/data/bvh_to_smpl.h"
#include "lf/data/interhuman.h"
#include "lf/io/bvh.h"
#include "lf/io/npy.h"
#include "lf/io/yaml_config.h"
#include "lf/motion/preprocess.h"
#include "tests/support/testing.h"

namespace {

namespace fs = std::filesystem;
using lf::data::InterHumanConfig;
using lf::data::InterHumanDataset;
using lf::test::shared_path;

const std::string kCmu = "data/two_person/cmu_18_01_19_01_walk_shake_hands/";
constexpr int64_t kGarbagePos = 7;    // value of the 40 non-body position joints (cols 66:186)
constexpr int64_t kGarbageRot = -5;   // value of the 30 hand rotations (cols 312:492)
const char* kCaptions = "two people walk towards each other and shake right hands\n"
                        "  one turns counterclockwise to the left  \n";

/// Identity-ish local 6D rotations (T, 21, 6): identity with R01 = 0.001 * t * (joint + 1).
torch::Tensor rot6d(int64_t t) {
  auto r = torch::tensor({1.0, 0.0, 0.0, 1.0, 0.0, 0.0}, torch::kFloat32).repeat({t, 21, 1});
  auto ramp = torch::arange(t, torch::kFloat32).unsqueeze(1) * (torch::arange(21, torch::kFloat32) + 1) * 1e-3;
  r.select(2, 1).copy_(ramp);
  return r;
}

/// The (T, 192) raw motion the loader must extract: Z-up body joints | 6D of joints 1..21.
torch::Tensor expected_raw(const torch::Tensor& joints_yup /*(T,22,3)*/) {
  const int64_t t = joints_yup.size(0);
  auto zup = lf::motion::yup_to_raw_zup(joints_yup.to(torch::kFloat32)).reshape({t, 66});
  return torch::cat({zup, rot6d(t).reshape({t, 126})}, 1);
}

/// (T, 492) InterHuman file: body positions, garbage other joints, 6D rotations, garbage hands.
torch::Tensor file_492(const torch::Tensor& joints_yup) {
  const int64_t t = joints_yup.size(0);
  auto raw = expected_raw(joints_yup);
  auto out = torch::empty({t, 492}, torch::kFloat32);
  out.slice(1, 0, 66).copy_(raw.slice(1, 0, 66));
  out.slice(1, 66, 186).fill_(kGarbagePos);
  out.slice(1, 186, 312).copy_(raw.slice(1, 66, 192));
  out.slice(1, 312, 492).fill_(kGarbageRot);
  return out;
}

void write_text(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}

struct Pair {
  torch::Tensor a, b;  // (T, 22, 3) Y-up metres
};

/// Derived CMU pair (76 frames) and the same pair from the BVH at 200 fps (504 frames, long).
struct Clips {
  Pair shake, long_shake;
  Clips() {
    shake = {lf::io::read_npy(shared_path(kCmu + "derived_smpl22_approx/person1_18_01.npy")),
             lf::io::read_npy(shared_path(kCmu + "derived_smpl22_approx/person2_19_01.npy"))};
    lf::data::BvhSmplConfig cfg;
    lf::io::load_config(lf::test::source_path("configs/data/cmu_smpl22.yaml"), cfg);
    cfg.fps = 200;
    auto j = lf::data::bvh_characters_to_smpl22({lf::io::read_bvh(shared_path(kCmu + "18_01.bvh")),
                                                 lf::io::read_bvh(shared_path(kCmu + "19_01.bvh"))},
                                                cfg);  // (2, 504, 22, 3)
    long_shake = {j[0].to(torch::kFloat32), j[1].to(torch::kFloat32)};
  }
};

const Clips& clips() {
  static const Clips c;
  return c;
}

/// ids: 1 shake (train), 2 long (train), 3 ignored (train), 6 short (train), 4 swapped pair (val),
/// 5 first 40 frames (test), 7 in no split.
void build_dataset(const std::string& root) {
  const auto& c = clips();
  auto put = [&](const std::string& id, const torch::Tensor& a, const torch::Tensor& b) {
    fs::create_directories(root + "/motions_processed/person1");
    fs::create_directories(root + "/motions_processed/person2");
    lf::io::write_npy(root + "/motions_processed/person1/" + id + ".npy", file_492(a));
    lf::io::write_npy(root + "/motions_processed/person2/" + id + ".npy", file_492(b));
    write_text(root + "/annots/" + id + ".txt", kCaptions);
  };
  put("1", c.shake.a, c.shake.b);
  put("2", c.long_shake.a, c.long_shake.b);
  put("3", c.shake.a, c.shake.b);
  put("4", c.shake.b, c.shake.a);
  put("5", c.shake.a.slice(0, 0, 40), c.shake.b.slice(0, 0, 40));
  put("6", c.shake.a.slice(0, 0, 10), c.shake.b.slice(0, 0, 10));
  put("7", c.shake.a, c.shake.b);
  write_text(root + "/train.txt", "1\n2\n3\n6");  // no newline after the last id
  write_text(root + "/val.txt", "4\r\n");
  write_text(root + "/test.txt", "5\n");
  write_text(root + "/ignore_list.txt", "3\n");
}

InterHumanConfig config(const std::string& root, const std::string& split, bool swaps = false) {
  InterHumanConfig cfg;
  cfg.data_root = root;
  cfg.split = split;
  cfg.swap_before = cfg.swap_after = swaps;
  return cfg;
}

int64_t find(const InterHumanDataset& ds, const std::string& name) {
  for (int64_t i = 0; i < ds.size(); ++i)
    if (ds.entry(i).name == name) return i;
  ADD_FAILURE() << "no entry " << name;
  return 0;
}

std::string error_of(const InterHumanConfig& cfg) {
  try {
    InterHumanDataset ds(cfg);
  } catch (const lf::Error& e) {
    return e.what();
  }
  return "";
}

class InterHuman : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new lf::test::TempDir();
    build_dataset(dir_->path());
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static lf::test::TempDir* dir_;
  const std::string& root() const { return dir_->path(); }
};
lf::test::TempDir* InterHuman::dir_ = nullptr;

TEST_F(InterHuman, SplitCountsIgnoreListShortFilesAndMirrors) {
  InterHumanDataset train(config(root(), "train"));
  std::vector<std::string> names;
  for (const auto& e : train.entries()) names.push_back(e.name);
  EXPECT_EQ(names, (std::vector<std::string>{"1", "1_swap", "2", "2_swap"}));
  EXPECT_EQ(train.stats().split_ids, 4);
  EXPECT_EQ(train.stats().ignored, 1);
  EXPECT_EQ(train.stats().too_short, 1);
  EXPECT_EQ(train.stats().found, 2);
  EXPECT_EQ(train.entry(find(train, "2")).frames, 504);
  // Mirrored captions: left <-> right, counterclockwise -> countercounterclockwise (upstream quirk).
  EXPECT_EQ(train.entry(1).texts[0], "two people walk towards each other and shake left hands");
  EXPECT_EQ(train.entry(1).texts[1], "  one turns countercounterclockwise to the right  ");
  EXPECT_EQ(train.entry(5).name, "1_swap");  // index wraps like item % len

  auto no_mirror = config(root(), "train");
  no_mirror.mirror = false;
  EXPECT_EQ(InterHumanDataset(no_mirror).size(), 2);
  InterHumanDataset val(config(root(), "val")), test(config(root(), "test"));
  ASSERT_EQ(val.size(), 1);  // mirror copies are train-only
  EXPECT_EQ(val.entry(0).name, "4");
  ASSERT_EQ(test.size(), 1);
  EXPECT_EQ(test.entry(0).frames, 40);
}

TEST_F(InterHuman, ItemWithoutSwapsIsProcessPersonPlusRigidTransform) {
  InterHumanDataset ds(config(root(), "train"));
  const int64_t i = find(ds, "1");
  // The loader keeps exactly the body columns (garbage columns never leak in).
  const auto raw1 = expected_raw(clips().shake.a), raw2 = expected_raw(clips().shake.b);  // (76, 192)
  EXPECT_TRUE(torch::equal(ds.raw_motion(i, 1), raw1));
  EXPECT_TRUE(torch::equal(ds.raw_motion(i, 2), raw2));

  auto gen = lf::make_generator(3);
  auto item = ds.get(i, gen);
  EXPECT_EQ(item.length, 75);
  EXPECT_FALSE(item.swapped_before || item.swapped_after);
  const auto p1 = lf::motion::process_person(raw1), p2 = lf::motion::process_person(raw2);
  const auto f2 = lf::motion::rigid_transform(lf::motion::relative_transform(p1, p2), p2.features);
  EXPECT_TRUE(torch::equal(item.motion1.slice(0, 0, 75), p1.features));
  EXPECT_TRUE(torch::equal(item.motion2.slice(0, 0, 75), f2));
  EXPECT_TRUE(torch::equal(item.motion1.slice(1, 132, 258).slice(0, 0, 75), raw1.slice(1, 66, 192).slice(0, 0, 75)));
  EXPECT_EQ(item.motion1.sizes().vec(), (std::vector<int64_t>{300, 262}));
  EXPECT_EQ(item.motion1.scalar_type(), torch::kFloat32);
  EXPECT_EQ(item.motion1.slice(0, 75).abs().sum().item<double>(), 0.0);
  EXPECT_EQ(item.motion2.slice(0, 75).abs().sum().item<double>(), 0.0);
  // Person 1 starts at the origin; person 2 keeps the recorded ~1.98 m root separation.
  EXPECT_NEAR(item.motion1[0][0].item<double>(), 0.0, 1e-6);
  EXPECT_NEAR(item.motion1[0][2].item<double>(), 0.0, 1e-6);
  const double sep = std::hypot(item.motion2[0][0].item<double>(), item.motion2[0][2].item<double>());
  EXPECT_NEAR(sep, 1.98, 0.05);
  std::set<std::string> stripped = {"two people walk towards each other and shake right hands",
                                    "one turns counterclockwise to the left"};
  EXPECT_TRUE(stripped.count(item.text)) << item.text;

  // The mirrored entry is the same pipeline on swap_left_right of both raw motions.
  auto m = ds.get(find(ds, "1_swap"), gen);
  const auto q1 = lf::motion::process_person(lf::motion::swap_left_right(raw1));
  EXPECT_TRUE(torch::equal(m.motion1.slice(0, 0, 75), q1.features));
  EXPECT_GT((m.motion1 - item.motion1).abs().max().item<double>(), 0.01);
}

TEST_F(InterHuman, LongClipIsCroppedReproduciblyFromTheGenerator) {
  InterHumanDataset ds(config(root(), "train", /*swaps=*/true));
  const int64_t i = find(ds, "2");
  std::set<int64_t> starts;
  std::set<std::string> texts;
  int before = 0, after = 0;
  const int kSeeds = 24;
  for (int s = 0; s < kSeeds; ++s) {
    auto g1 = lf::make_generator(s), g2 = lf::make_generator(s);
    auto a = ds.get(i, g1), b = ds.get(i, g2);
    EXPECT_TRUE(torch::equal(a.motion1, b.motion1) && torch::equal(a.motion2, b.motion2)) << "seed " << s;
    EXPECT_EQ(a.text, b.text);
    EXPECT_EQ(a.length, 299);  // 300 raw frames -> 299 feature frames
    EXPECT_GE(a.crop_start, 0);
    EXPECT_LT(a.crop_start, 504 - 300);
    starts.insert(a.crop_start);
    texts.insert(a.text);
    before += a.swapped_before;
    after += a.swapped_after;
  }
  EXPECT_GE(starts.size(), 12u);  // different seeds, different crops
  EXPECT_EQ(texts.size(), 2u);
  EXPECT_GT(before, 0);
  EXPECT_LT(before, kSeeds);
  EXPECT_GT(after, 0);
  EXPECT_LT(after, kSeeds);

  // A crop is process_person of exactly that raw window; swaps off keeps the same crop start.
  InterHumanDataset plain(config(root(), "train", false));
  auto g = lf::make_generator(5), g_swap = lf::make_generator(5);
  auto item = plain.get(i, g);
  EXPECT_EQ(item.crop_start, ds.get(i, g_swap).crop_start);
  const auto window = ds.raw_motion(i, 1).slice(0, item.crop_start, item.crop_start + 300);
  EXPECT_TRUE(torch::equal(item.motion1.slice(0, 0, 299), lf::motion::process_person(window).features));
}

TEST_F(InterHuman, SpeedStretchesBothRawMotionsBeforeProcessing) {
  const auto raw1 = expected_raw(clips().shake.a), raw2 = expected_raw(clips().shake.b);  // (76, 192)
  // A fixed speed of 2 takes every second raw frame (no draw); process_person runs on that.
  auto fixed = config(root(), "train");
  fixed.speed = {2.0, 2.0};
  InterHumanDataset ds2(fixed);
  auto g = lf::make_generator(3);
  auto fast = ds2.get(find(ds2, "1"), g);
  EXPECT_EQ(fast.speed, 2.0);
  EXPECT_EQ(fast.length, 37);  // 38 raw frames (0, 2, ..., 74) -> 37 feature frames
  const auto s1 = lf::data::time_stretch(raw1, 2.0), s2 = lf::data::time_stretch(raw2, 2.0);
  EXPECT_TRUE(torch::equal(s1, raw1.slice(0, 0, 76, 2)));
  const auto p1 = lf::motion::process_person(s1), p2 = lf::motion::process_person(s2);
  EXPECT_TRUE(torch::allclose(fast.motion1.slice(0, 0, 37), p1.features, 1e-5, 1e-6));
  const auto f2 = lf::motion::rigid_transform(lf::motion::relative_transform(p1, p2), p2.features);
  EXPECT_TRUE(torch::allclose(fast.motion2.slice(0, 0, 37), f2, 1e-5, 1e-5));
  // The root's per-frame velocity doubles against the item as recorded.
  InterHumanDataset plain(config(root(), "train"));
  auto g0 = lf::make_generator(3);
  auto slow = plain.get(find(plain, "1"), g0);
  auto root_speed = [](const torch::Tensor& f, int64_t n) {  // mean |v_xz| of the pelvis, (n, 262) features
    const auto v = f.slice(0, 0, n).slice(1, 66, 69);  // pelvis velocity (n, 3)
    return v.index({torch::indexing::Slice(), torch::tensor({0, 2})}).norm(2, 1).mean().item<double>();
  };
  EXPECT_NEAR(root_speed(fast.motion1, 37) / root_speed(slow.motion1, 75), 2.0, 0.1);
  // A fractional speed interpolates between neighbouring raw frames.
  const auto half = lf::data::time_stretch(raw1, 0.5);  // (151, 192)
  EXPECT_EQ(half.size(0), 151);
  EXPECT_TRUE(torch::allclose(half[3], 0.5 * (raw1[1] + raw1[2]), 1e-5, 1e-6));

  // A range draws s log-uniformly from the item generator: reproducible, inside it, not constant.
  auto ranged = config(root(), "train");
  ranged.speed = {0.8, 1.25};
  InterHumanDataset dsr(ranged);
  std::set<int64_t> lengths;
  for (int seed = 0; seed < 16; ++seed) {
    auto ga = lf::make_generator(seed), gb = lf::make_generator(seed);
    auto a = dsr.get(find(dsr, "1"), ga), b = dsr.get(find(dsr, "1"), gb);
    EXPECT_EQ(a.speed, b.speed);
    EXPECT_TRUE(torch::equal(a.motion1, b.motion1));
    EXPECT_GE(a.speed, 0.8);
    EXPECT_LE(a.speed, 1.25);
    EXPECT_EQ(a.length, static_cast<int64_t>(std::floor(75.0 / a.speed + 1e-9)));
    lengths.insert(a.length);
  }
  EXPECT_GE(lengths.size(), 6u);

  for (std::vector<double> bad : {std::vector<double>{1.5, 1.0}, {0.1, 1.0}, {1.0}, {1.0, 5.0}}) {
    auto cfg = config(root(), "train");
    cfg.speed = bad;
    const auto msg = error_of(cfg);
    EXPECT_NE(msg.find("speed: got ["), std::string::npos) << msg;
  }
}

TEST_F(InterHuman, SwapsGiveOneOfTheFourPersonOrders) {
  InterHumanDataset ds(config(root(), "train", true));
  const int64_t i = find(ds, "1");
  auto cfg_nc = config(root(), "train", true);
  cfg_nc.cache = false;
  InterHumanDataset uncached(cfg_nc);
  const auto r1 = ds.raw_motion(i, 1), r2 = ds.raw_motion(i, 2);
  auto pipeline = [](const torch::Tensor& x, const torch::Tensor& y) {
    auto p = lf::motion::process_person(x), q = lf::motion::process_person(y);
    return std::make_pair(p.features, lf::motion::rigid_transform(lf::motion::relative_transform(p, q), q.features));
  };
  const auto a = pipeline(r1, r2), b = pipeline(r2, r1);
  for (int s = 0; s < 16; ++s) {
    auto g = lf::make_generator(100 + s), g2 = lf::make_generator(100 + s);
    auto it = ds.get(i, g);
    auto first = it.swapped_before ? b : a;
    if (it.swapped_after) std::swap(first.first, first.second);
    EXPECT_TRUE(torch::equal(it.motion1.slice(0, 0, 75), first.first)) << "seed " << s;
    EXPECT_TRUE(torch::equal(it.motion2.slice(0, 0, 75), first.second)) << "seed " << s;
    auto un = uncached.get(i, g2);
    EXPECT_TRUE(torch::equal(un.motion1, it.motion1) && torch::equal(un.motion2, it.motion2)) << "cache=false";
  }
}

TEST_F(InterHuman, BatchShapesLengthsAndMask) {
  InterHumanDataset ds(config(root(), "train", true));
  auto gen = ds.make_generator();
  auto batch = ds.get_batch({0, 2, 1}, gen);
  EXPECT_EQ(batch.motions.sizes().vec(), (std::vector<int64_t>{3, 300, 524}));
  EXPECT_EQ(batch.motions.scalar_type(), torch::kFloat32);
  EXPECT_EQ(batch.lengths.scalar_type(), torch::kLong);
  EXPECT_EQ(std::vector<int64_t>(batch.lengths.data_ptr<int64_t>(), batch.lengths.data_ptr<int64_t>() + 3),
            (std::vector<int64_t>{75, 299, 75}));
  EXPECT_EQ(batch.mask.sizes().vec(), (std::vector<int64_t>{3, 300}));
  EXPECT_TRUE(torch::equal(batch.mask.sum(1).to(torch::kLong), batch.lengths));
  EXPECT_EQ(batch.mask[0][74].item<float>(), 1.0f);
  EXPECT_EQ(batch.mask[0][75].item<float>(), 0.0f);
  EXPECT_EQ(batch.motions[0].slice(0, 75).abs().sum().item<double>(), 0.0);
  EXPECT_GT(batch.motions[0][74].abs().sum().item<double>(), 0.0);
  EXPECT_EQ(batch.names, (std::vector<std::string>{"1", "2", "1_swap"}));
  EXPECT_EQ(batch.texts.size(), 3u);
  EXPECT_THROW(lf::data::collate({}), lf::Error);
}

TEST(InterHumanErrors, EachBadInputNamesTheFile) {
  lf::test::TempDir dir;
  const std::string r = dir.path();
  build_dataset(r);
  auto msg = error_of(config(r + "/nope", "train"));
  EXPECT_NE(msg.find("is not a directory"), std::string::npos) << msg;

  fs::remove(r + "/val.txt");
  msg = error_of(config(r, "val"));
  EXPECT_NE(msg.find(r + "/val.txt: missing split file"), std::string::npos) << msg;

  fs::remove(r + "/annots/5.txt");
  msg = error_of(config(r, "test"));
  EXPECT_NE(msg.find("annots/5.txt: missing annots file"), std::string::npos) << msg;

  fs::remove(r + "/motions_processed/person2/2.npy");
  msg = error_of(config(r, "train"));
  EXPECT_NE(msg.find("person2/2.npy: person2 file missing"), std::string::npos) << msg;

  lf::io::write_npy(r + "/motions_processed/person2/2.npy", torch::zeros({20, 491}));
  msg = error_of(config(r, "train"));
  EXPECT_NE(msg.find("person2/2.npy: InterHuman motion must have shape (T, 492)"), std::string::npos) << msg;

  lf::io::write_npy(r + "/motions_processed/person2/2.npy", torch::zeros({20, 492}));
  msg = error_of(config(r, "train"));
  EXPECT_NE(msg.find("person2/2.npy: person2 has 20 frames but person1"), std::string::npos) << msg;

  auto bad = config(r, "dev");
  EXPECT_THROW(bad.validate(), lf::Error);
  EXPECT_THROW(lf::data::load_interhuman_motion(r + "/none.npy"), lf::Error);
}

}  // namespace
