// lf/data/mocap_set_detail.h — internal pieces of the mocap-set builder shared by mocap_set.cpp
// (sources, splits, pair plans) and mocap_set_write.cpp (the build, files, report). Not installed API.
#pragma once

#include <torch/torch.h>

#include <map>
#include <string>
#include <vector>

#include "lf/data/mocap_set.h"
#include "lf/data/pairing.h"

namespace lf::data {

enum class Split { kTrain, kVal, kTest };
const char* split_name(Split s);

struct BnClip {
  std::string name;               ///< file stem, e.g. dataset-1_walk_normal_001
  std::string content, style;     ///< labels without the dataset prefix
  torch::Tensor joints;           ///< (T, 22, 3) float64 metres, Y up
  Split split = Split::kTrain;
};

/// One Bandai-Namco pair to build: clip a as person 1, clip b placed by `opt`.
struct PairPlan {
  size_t a = 0, b = 0;
  int64_t k = 0;                  ///< partner number of clip a
  Formation formation = Formation::kSideBySide;
  PairingOptions opt;
  int64_t offset_b = 0;           ///< first frame of b used (b longer than a)
  bool mirror_b = false;          ///< b is a itself, mirrored (dances)
};

std::vector<BnClip> load_bandai_namco(const BandaiNamcoSourceConfig& cfg, std::vector<std::string>& warnings,
                                      const BuildProgress& progress);
/// Per content: test / val / train shares of its clips (split.seed).
void assign_bn_splits(std::vector<BnClip>& clips, const SplitConfig& s);
/// Per subject session: its split (split.seed + 1).
std::map<std::string, Split> sbu_session_splits(const std::vector<std::string>& sessions, const SplitConfig& s);
/// `partners` plans per clip (split.seed + 2): locomotion alternates side by side / following with
/// a clip of the same content, gestures and attacks face a gesture clip, dances a dance.
std::vector<PairPlan> plan_bn_pairs(const std::vector<BnClip>& clips, const BandaiNamcoSourceConfig& cfg,
                                    const PairingConfig& pc, uint64_t seed);
/// "a | b | c" -> {"a", "b", "c"}; lf::Error naming `what` for an empty caption.
std::vector<std::string> split_captions(const std::string& s, const std::string& what);

}  // namespace lf::data
