// lf/data/bvh_to_smpl.h — BVH characters -> SMPL-22 joint positions (metres, BVH up axis, 30 fps).
//
// A joint map config (configs/data/*.yaml) lists, in SMPL-22 order, which BVH joint stands for
// each SMPL joint; an entry "A+B" is the midpoint of BVH joints A and B (CMU has no spine2 or
// collar joints of its own), "A*0.3+B*0.7" a weighted sum (lf/data/joint_map.h). Then: unit scale (metres per BVH unit), an optional leading T-pose
// frame dropped, and resampling to `fps` (exact decimation when the source rate is an integer
// multiple, else linear interpolation of the positions). Several characters recorded in one world
// frame and on one clock (one BVH each) map to one (P, T, 22, 3) tensor.
#pragma once

#include <torch/torch.h>

#include <string>
#include <utility>
#include <vector>

#include "lf/core/config.h"
#include "lf/io/bvh.h"

namespace lf::data {

struct BvhSmplConfig : lf::Config {
  std::vector<std::string> joints;  ///< 22 BVH joint names (or "A+B") in SMPL-22 order
  double unit_scale = 1.0;          ///< metres per BVH unit
  double fps = 30.0;                ///< output frame rate
  bool skip_first_frame = false;    ///< drop frame 0 (a T-pose) before resampling
  double fps_tolerance = 1e-3;      ///< |src/fps - k| below this = exact decimation by k

  void visit_fields(lf::FieldVisitor& v) override;
  void validate() const override;
};

/// Resolves cfg.joints against `bvh` (lf/data/joint_map.h): (22, J) float64 weights over
/// Bvh::joints. lf::Error names the entry and lists the BVH's joints.
torch::Tensor resolve_joint_map(const io::Bvh& bvh, const BvhSmplConfig& cfg);

/// Resamples (T_src, ...) frames at src_fps to dst_fps: times k/dst_fps within the clip.
/// Exact decimation (every k-th frame, from frame 0) when src_fps/dst_fps is within `tolerance`
/// of an integer k; otherwise linear interpolation. float64 in, float64 out.
torch::Tensor resample_frames(const torch::Tensor& x, double src_fps, double dst_fps, double tolerance = 1e-3);

/// One character: (T, 22, 3) float64 metres at cfg.fps, BVH axes (Y up for CMU / AIST++).
torch::Tensor bvh_to_smpl22(const io::Bvh& bvh, const BvhSmplConfig& cfg);

/// Several characters on one clock: (P, T, 22, 3) float64; T = the shortest character. The
/// frame times must agree (lf::Error naming both files otherwise).
torch::Tensor bvh_characters_to_smpl22(const std::vector<io::Bvh>& characters, const BvhSmplConfig& cfg);

}  // namespace lf::data
