// lf/io/bvh.h — Biovision Hierarchy (BVH) reader.
//
// Owns the text format only: HIERARCHY (ROOT / JOINT / End Site blocks, OFFSET, CHANNELS with any
// count and order per joint), MOTION (Frames:, Frame Time:, one line of values per frame). LF or
// CRLF line ends, tabs or spaces, any number of joints and several ROOTs. Malformed input throws
// one lf::Error line "<file>:<line>: <what is wrong>". Forward kinematics lives in lf/data/bvh_fk.h.
#pragma once

#include <torch/torch.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace lf::io {

/// One BVH channel. Position channels translate, rotation channels rotate (degrees).
enum class BvhChannel { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

/// "Xposition", ... as written in BVH files.
const char* channel_name(BvhChannel c);
/// True for the three rotation channels.
bool is_rotation(BvhChannel c);
/// 0, 1, 2 for X, Y, Z.
int channel_axis(BvhChannel c);

struct BvhJoint {
  std::string name;                 ///< End sites are named "<parent>_End"
  int parent = -1;                  ///< index into Bvh::joints, -1 for a ROOT
  std::array<double, 3> offset{};   ///< OFFSET, BVH units
  std::vector<BvhChannel> channels; ///< in file order (empty for end sites)
  int64_t channel_start = 0;        ///< first column of this joint in Bvh::motion
  bool end_site = false;
};

struct Bvh {
  std::string path;                 ///< file (or name) it was read from, for messages
  std::vector<BvhJoint> joints;     ///< depth-first file order; parents precede children
  int64_t frames = 0;
  double frame_time = 0;            ///< seconds per frame
  torch::Tensor motion;             ///< (frames, num_channels()) float64, BVH units / degrees

  int64_t num_channels() const;
  /// Index of the joint called `name`, or -1.
  int find_joint(const std::string& name) const;
  /// Comma-separated joint names (for error messages).
  std::string joint_names() const;
};

/// Reads and validates a BVH file, plain or gzip-compressed (e.g. .bvh.gz, recognised by its
/// magic bytes). Throws lf::Error "<path>:<line>: ..." on malformed input.
Bvh read_bvh(const std::string& path);

/// Parses BVH text held in memory; `name` stands for the file in error messages.
Bvh parse_bvh(const std::string& text, const std::string& name);

}  // namespace lf::io
