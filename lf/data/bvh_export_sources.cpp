// lf/data/bvh_export_sources.cpp — the JSON / InterGen-NPY exports and read_joints_source.
#include <cmath>
#include <filesystem>

#include "lf/core/error.h"
#include "lf/data/bvh_export.h"
#include "lf/io/npy.h"
#include "lf/motion/features.h"
#include "lf/motion/preprocess.h"
#include "lf/motion/skeleton.h"

namespace lf::data {
namespace {

namespace fs = std::filesystem;
using motion::kNumJoints;
constexpr int64_t kMaxPeople = 17;  ///< a leader and up to 16 followers (lf generate followers)

torch::Tensor as_persons(const torch::Tensor& joints, const char* what) {  // -> (P, T, 22, 3)
  LF_CHECK(joints.defined() && (joints.dim() == 3 || joints.dim() == 4) && joints.size(-2) == kNumJoints &&
               joints.size(-1) == 3,
           "{}: joints have shape {}, expected (T, 22, 3) or (P, T, 22, 3)", what,
           joints.defined() ? lf::detail::shape_str(joints.sizes().vec()) : std::string("(undefined)"));
  return joints.dim() == 3 ? joints.unsqueeze(0) : joints;
}

/// A joints .npy: (T, 22, 3) -> (1, T, 22, 3), (P, T, 22, 3) kept; float32; finite.
torch::Tensor read_joints_npy(const std::string& path) {
  LF_CHECK(fs::is_regular_file(path), "{}: no such file (expected a generation folder or a joints .npy)", path);
  LF_CHECK(fs::path(path).extension() == ".npy", "{}: expected a .npy joints file or a generation folder", path);
  auto j = io::read_npy(path);
  LF_CHECK((j.dim() == 3 || (j.dim() == 4 && j.size(0) >= 1 && j.size(0) <= kMaxPeople)) && j.size(-2) == kNumJoints &&
               j.size(-1) == 3 && j.size(-3) >= 1,
           "{}: joints array has shape {}, expected (T, 22, 3) or (P, T, 22, 3) SMPL-22 positions, 1 <= P <= 17", path,
           lf::detail::shape_str(j.sizes().vec()));
  LF_CHECK(j.is_floating_point(), "{}: joints array has dtype {}, expected float32 or float64", path,
           std::string(j.dtype().name()));
  j = j.to(torch::kFloat32);
  LF_CHECK(torch::isfinite(j).all().item<bool>(), "{}: joints contain NaN or infinite values", path);
  return j.dim() == 3 ? j.unsqueeze(0) : j;
}

}  // namespace

io::Json joints_json(const torch::Tensor& joints, double fps) {
  LF_CHECK(fps > 0 && std::isfinite(fps), "JSON export: fps = {}, expected > 0", fps);
  const auto all = as_persons(joints, "JSON export").to(torch::kFloat64).contiguous();
  auto acc = all.accessor<double, 4>();
  io::Json persons = io::Json::array();
  for (int64_t p = 0; p < all.size(0); ++p) {
    io::Json frames = io::Json::array();
    for (int64_t t = 0; t < all.size(1); ++t) {
      io::Json js = io::Json::array();
      for (int64_t j = 0; j < kNumJoints; ++j) {
        io::Json xyz = io::Json::array();
        for (int d = 0; d < 3; ++d) xyz.push_back(std::round(acc[p][t][j][d] * 1e6) / 1e6);  // micrometres
        js.push_back(xyz);
      }
      frames.push_back(js);
    }
    persons.push_back(frames);
  }
  io::Json bones = io::Json::array();
  for (const auto& b : motion::bones()) bones.push_back(io::Json::array({io::Json(b.first), io::Json(b.second)}));
  io::Json names = io::Json::array();
  for (const char* n : motion::kJointNames) names.push_back(io::Json(n));
  io::Json out = io::Json::object();
  out.set("fps", fps);
  out.set("units", "metres");
  out.set("up", "+y");
  out.set("joint_names", names);
  out.set("bones", bones);
  out.set("joints", persons);
  return out;
}

torch::Tensor intergen_features(const torch::Tensor& joints) {
  const auto all = as_persons(joints, "NPY export");
  LF_CHECK(all.size(0) <= 2 && all.size(1) >= 2,
           "NPY export: InterGen's layout needs 1 or 2 persons and >= 2 frames, got joints of shape {}",
           lf::detail::shape_str(joints.sizes().vec()));
  auto raw = [&](int64_t p) {  // (T, 192) Z-up, identity rotations
    return motion::make_raw(motion::yup_to_raw_zup(all[p].to(torch::kFloat32)));
  };
  const auto p1 = motion::process_person(raw(0));
  if (all.size(0) == 1) return p1.features.to(torch::kFloat32);  // (T-1, 262)
  const auto p2 = motion::process_person(raw(1));
  const auto rel = motion::relative_transform(p1, p2);                  // (3)
  auto f2 = motion::rigid_transform(rel, p2.features);                  // (T-1, 262)
  return torch::stack({p1.features, f2}, 1).to(torch::kFloat32);        // (T-1, 2, 262)
}

JointsSource read_joints_source(const std::vector<std::string>& inputs) {
  LF_CHECK(!inputs.empty() && inputs.size() <= 2,
           "expected a generation folder, a joints .npy, or two per-person .npy files; got {} inputs", inputs.size());
  JointsSource s;
  const fs::path first(inputs[0]);
  if (fs::is_directory(first)) {
    LF_CHECK(inputs.size() == 1, "{}: a generation folder is given alone (got a second input '{}')", inputs[0],
             inputs[1]);
    const fs::path jp = first / "joints.npy";
    if (!fs::exists(jp) && fs::exists(first / "sample_0" / "joints.npy"))
      throw Error(fmt::format("{}: holds several samples; give one of them, e.g. {}", inputs[0],
                              (first / "sample_0").string()));
    LF_CHECK(fs::exists(jp), "{}: not a generation folder (no joints.npy in it)", inputs[0]);
    s.joints = read_joints_npy(jp.string());
    s.folder = first.string();
    s.name = first.filename().empty() ? first.parent_path().filename().string() : first.filename().string();
    if (fs::exists(first / "motion.npy")) {
      auto m = io::read_npy((first / "motion.npy").string());
      if (m.dim() == 3 && m.size(1) >= 1 && m.size(2) == motion::kFeatDim) s.motion = m.to(torch::kFloat32);
    }
    // report.json: here, or in the parent of a sample_<k> folder.
    fs::path rp = first / "report.json";
    if (!fs::exists(rp) && first.filename().string().rfind("sample_", 0) == 0) rp = first.parent_path() / "report.json";
    if (fs::exists(rp)) {
      const io::Json r = io::read_json(rp.string());
      if (r.contains("text") && r.at("text").is_string()) s.caption = r.at("text").as_string();
      const bool guided = r.contains("guided") && r.at("guided").type() == io::Json::Type::kBool && r.at("guided").as_bool();
      if (guided && r.contains("config") && r.at("config").contains("guidance")) {
        const auto& g = r.at("config").at("guidance");
        if (g.contains("pace") && g.at("pace").contains("leader") && g.at("pace").at("leader").is_string()) {
          const std::string l = g.at("pace").at("leader").as_string();
          s.leader = l == "2" ? 1 : 0;  // "1" and "both" show person 1
        }
      }
    }
  } else {
    s.joints = read_joints_npy(inputs[0]);
    s.name = first.stem().string();
    if (inputs.size() == 2) {
      auto b = read_joints_npy(inputs[1]);
      LF_CHECK(s.joints.size(0) == 1 && b.size(0) == 1, "{} + {}: two files must each hold one person (T, 22, 3)",
               inputs[0], inputs[1]);
      const int64_t T = std::min(s.joints.size(1), b.size(1));
      s.joints = torch::cat({s.joints.slice(1, 0, T), b.slice(1, 0, T)}, 0);  // (2, T, 22, 3)
    }
  }
  if (s.leader >= s.joints.size(0)) s.leader = -1;
  return s;
}

}  // namespace lf::data
