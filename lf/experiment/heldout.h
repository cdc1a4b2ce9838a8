// lf/experiment/heldout.h — `lf heldout`: does a model move like the held-out ground truth? Text-only
// samples for the captions of a split of an lf dataset folder (lf/data/mocap_set.h), compared with
// those clips by the same metric code (lf::eval foot skating and bone-length std, capsule
// penetration, and floor contact): per item and aggregated, split by whether the item's people
// touch (manifest.json "contact"). Library code: returns the report, prints nothing.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "lf/experiment/generate.h"
#include "lf/io/json.h"

namespace lf::experiment {

struct HeldoutConfig : Config {
  std::string base;                ///< lf generate YAML: model, assets, diffusion, device, seed (its text, length,
                                   ///< trajectory are not used)
  std::vector<std::string> set;    ///< overrides "key=value" applied to the base
  std::string data_root;           ///< an `lf dataset` folder (annots/, motions_processed/, <split>.txt, manifest.json)
  std::string split = "test";
  int64_t max_items = 0;           ///< the first N ids of the split (0 = all)
  int64_t samples = 1;             ///< generated samples per item (seeds seed, seed + 1, ...)
  int64_t max_frames = 150;        ///< items are compared on their first min(length, max_frames) frames
  void visit_fields(FieldVisitor& v) override;
  void validate() const override;
};

/// Per-person motion quality of a pair (2, T, 22, 3) metres, Y up, floor at y = 0.
struct MotionQuality {
  double foot_skating_ratio = 0;   ///< mean of the two persons (lf::eval::foot_skating_ratio)
  double bone_length_std_m = 0;    ///< mean of the two persons (lf::eval::bone_length_std)
  double floor_height_m = 0;       ///< mean over persons of the median per-frame lowest foot-joint height
  double floating_ratio = 0;       ///< frames where a person's lowest foot joint is > 0.10 m up (mean of persons)
  double penetration_ratio = 0;    ///< capsule penetration frames / frames
  double root_speed_mps = 0;       ///< mean of persons: horizontal root path length / duration (30 fps): a
                                   ///< model that stands still has no skating to show; this is its cost
  int64_t frames = 0;
};

/// Height of the lowest foot joint above which a person counts as floating (m).
constexpr double kFloatingHeightM = 0.10;

MotionQuality motion_quality(const torch::Tensor& joints, const motion::CapsuleConfig& capsules);

struct HeldoutResult {
  io::Json report;                 ///< {"items": [...], "summary": {"all"|"contact"|"no_contact": {"gt": {...}, "generated": {...}}}}
  std::string table_md;            ///< the summary as a Markdown table
  std::vector<std::string> notes;  ///< unknown prompt words etc. (callers print them)
};

/// (done, total) as items finish.
using HeldoutProgress = std::function<void(int64_t, int64_t)>;

HeldoutResult run_heldout(const HeldoutConfig& cfg, const HeldoutProgress& progress = {});

}  // namespace lf::experiment
