// lf/data/mocap_set.h — builds lf's real-data training set in InterHuman's layout from
// the mocap of ../shared/data, each source read in its own format:
//   Bandai-Namco (314 single-person clips, gzip BVH, content/style labels) -> two-person pairs
//     (lf/data/pairing.h: a partner clip placed side by side, behind or face to face);
//   SBU Kinect Interaction (282 two-person clips, Kinect text in a .tar.gz) -> pairs as captured;
//   real two-person BVH pairs (the CMU "walk, shake hands" trial).
// Labels become captions (lf/data/prompts.h). Whole source clips (Bandai-Namco) and whole subject
// sessions (SBU) go to one split, so nothing of a held-out clip is seen in training.
//
// Output folder (read back by lf/data/interhuman.h, so `lf train` with source: interhuman takes it):
//   motions_processed/person{1,2}/<id>.npy  (T, 492) float32, raw Z-up: 22 joint positions in cols
//                                           0:66, identity 6D rotations in 186:312, zeros elsewhere
//   annots/<id>.txt                          three captions
//   train.txt, val.txt, test.txt             ids
//   manifest.json                            per item: source, split, frames, contact, formation,
//                                           clips, placement; counts; mapping error per source;
//                                           SBU floor fits and cleaning; the config
//   README.md                                sources, licences and attributions
// The folder is written under a temporary name and renamed when complete.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "lf/core/config.h"
#include "lf/io/json.h"
#include "lf/motion/capsule.h"

namespace lf::data {

struct BandaiNamcoSourceConfig : lf::Config {
  std::vector<std::string> folders;  ///< dataset-1 / dataset-2 folders (*.bvh.gz + *.json + label files)
  std::string joint_map = "configs/data/bandai_namco_smpl22.yaml";
  int64_t partners = 3;              ///< pairs built with each clip as person 1
  int64_t min_frames = 30;           ///< shorter clips are skipped (30 fps frames)
  void visit_fields(lf::FieldVisitor& v) override;
};

struct SbuSourceConfig : lf::Config {
  std::string archive;               ///< sbu_skeleton_pos.tar.gz (or its unpacked folder); empty = unused
  std::string joint_map = "configs/data/sbu_smpl22.yaml";
  void visit_fields(lf::FieldVisitor& v) override;
};

struct RealPairsConfig : lf::Config {
  std::vector<std::string> clips;     ///< "a.bvh+b.bvh": two characters in one world frame
  std::vector<std::string> captions;  ///< one entry per clip, alternatives separated by " | "
  std::vector<std::string> joint_maps;///< one per clip or one for all
  std::vector<int64_t> contact;       ///< 1 when the clip's people touch (one per clip; empty = all 0)
  void visit_fields(lf::FieldVisitor& v) override;
  void validate() const override;
};

struct SplitConfig : lf::Config {
  double test_fraction = 0.12;  ///< of each Bandai-Namco content's clips and of the SBU sessions
  double val_fraction = 0.05;
  int64_t seed = 0;
  void visit_fields(lf::FieldVisitor& v) override;
  void validate() const override;
};

struct PairingConfig : lf::Config {
  std::vector<double> side_distance{0.9, 1.4};     ///< [min, max] m between the roots at frame 0
  std::vector<double> follow_distance{1.4, 2.2};
  std::vector<double> facing_distance{1.5, 2.5};
  double yaw_jitter_deg = 10;
  double clearance_m = 0.05;     ///< capsule gap both bodies keep in every frame
  double distance_step_m = 0.25;
  int64_t tries = 6;
  void visit_fields(lf::FieldVisitor& v) override;
  void validate() const override;
};

struct MocapSetConfig : lf::Config {
  BandaiNamcoSourceConfig bandai_namco;
  SbuSourceConfig sbu;
  RealPairsConfig real_pairs;
  SplitConfig split;
  PairingConfig pairing;
  motion::CapsuleConfig capsules;
  std::string reference_skeleton;  ///< t2m_tgt_offsets JSON (SMPL bone lengths) for the mapping-error report; empty = skip
  void visit_fields(lf::FieldVisitor& v) override;
  void validate() const override;
};

struct MocapSetReport {
  int64_t items = 0;
  int64_t train = 0, val = 0, test = 0;
  int64_t frames = 0;            ///< over all items (30 fps)
  int64_t rejected_pairs = 0;    ///< Bandai-Namco placements that never kept the clearance
  std::vector<std::string> warnings;  ///< skipped clips and the like (callers print them)
  io::Json manifest;             ///< what manifest.json holds
};

/// (stage, done, total) as the build goes on.
using BuildProgress = std::function<void(const std::string&, int64_t, int64_t)>;

/// Builds the set into `out_dir` (which must not exist yet). lf::Error naming the file / key for an
/// unreadable source, a label outside the prompt tables, or an existing out_dir.
MocapSetReport build_mocap_set(const MocapSetConfig& cfg, const std::string& out_dir, const BuildProgress& progress = {});

}  // namespace lf::data
