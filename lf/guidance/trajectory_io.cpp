// lf/guidance/trajectory_io.cpp — trajectory files: CSV with a header row, JSON (dense /
// waypoints / polyline), NPY (N, 2 | 3); and the dense CSV writer. Format: docs/trajectories.md.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "lf/core/error.h"
#include "lf/core/strings.h"
#include "lf/guidance/constraints.h"
#include "lf/guidance/trajectory.h"
#include "lf/guidance/trajectory_detail.h"
#include "lf/io/atomic_file.h"
#include "lf/io/json.h"
#include "lf/io/npy.h"
#include "lf/motion/features.h"

namespace lf::guidance {
namespace {

const char* const kCsvColumns = "frame, t (or time), x, y, z, mask, mask_x, mask_y, mask_z";
const char* const kJsonKeys = "type, fps, points, times, speed, mask, zones";
const char* const kZonePrefix = "zone:";  // CSV comment lines "# zone: circle X Z R"

torch::Tensor to_tensor(const std::vector<std::vector<double>>& rows, int64_t width) {
  auto t = torch::empty({static_cast<int64_t>(rows.size()), width}, torch::kFloat64);
  auto a = t.accessor<double, 2>();
  for (size_t i = 0; i < rows.size(); ++i)
    for (int64_t c = 0; c < width; ++c) a[i][c] = rows[i][c];
  return t;
}

/// A dense path of `rows` rows stretched to `frames`: said, because its speeds scale by the
/// ratio of their frame intervals.
void note_stretch(const std::string& path, int64_t rows, int64_t frames, std::vector<std::string>* notes) {
  if (!notes || frames == kNaturalLength || frames < 2 || rows < 2) return;
  const double scale = static_cast<double>(rows - 1) / static_cast<double>(frames - 1);
  if (std::abs(scale - 1) <= kStretchNoteFraction) return;
  notes->push_back(fmt::format("{}: {} rows stretched to {} frames, so the path's speeds are scaled by {:.2f} (give "
                               "one row per frame, a 'frame' column or timed waypoints to keep them)",
                               path, rows, frames, scale));
}

// ---- zones ------------------------------------------------------------------------------------

/// The "# zone: circle X Z R" comment lines of a CSV file, each checked (error: file:line).
std::vector<std::string> csv_zones(const std::string& path) {
  const std::string text = lf::io::read_file(path);
  std::vector<std::string> zones;
  size_t start = 0;
  for (int no = 1; start <= text.size(); ++no) {
    size_t nl = text.find('\n', start);
    if (nl == std::string::npos) nl = text.size();
    const std::string line = trim(text.substr(start, nl - start));
    start = nl + 1;
    if (line.empty() || line[0] != '#') continue;
    const std::string body = trim(line.substr(1));
    std::string head = body.substr(0, std::string(kZonePrefix).size());
    std::transform(head.begin(), head.end(), head.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (head != kZonePrefix) continue;  // any other comment
    zones.push_back(trim(body.substr(head.size())));
    parse_zone(zones.back(), fmt::format("{}:{}: zone", path, no));
  }
  return zones;
}

/// A JSON file's "zones": an array of one-line zones, each checked (error: the file and index).
std::vector<std::string> json_zones(const std::string& path) {
  const lf::io::Json root = lf::io::read_json(path);
  std::vector<std::string> zones;
  if (!root.is_object() || !root.contains("zones")) return zones;
  const auto& z = root.at("zones");
  LF_CHECK(z.is_array(), "{}: \"zones\" must be an array of strings like \"circle X Z R\", got {}", path, z.dump(-1));
  for (size_t i = 0; i < z.size(); ++i) {
    const auto what = fmt::format("{}: \"zones\"[{}]", path, i);
    LF_CHECK(z[i].is_string(), "{}: expected a string like \"circle X Z R\", got {}", what, z[i].dump(-1));
    zones.push_back(z[i].as_string());
    parse_zone(zones.back(), what);
  }
  return zones;
}

// ---- CSV --------------------------------------------------------------------------------------

Trajectory read_csv(const std::string& path, int64_t frames, double fps, std::vector<std::string>* notes) {
  const std::string text = lf::io::read_file(path);
  std::vector<std::pair<int, std::string>> lines;  // (1-based line number, content)
  size_t start = 0;
  for (int no = 1; start <= text.size(); ++no) {
    size_t nl = text.find('\n', start);
    if (nl == std::string::npos) nl = text.size();
    const std::string line = trim(text.substr(start, nl - start));
    if (!line.empty() && line[0] != '#') lines.emplace_back(no, line);
    start = nl + 1;
  }
  LF_CHECK(!lines.empty(), "{}: empty file (expected a header row such as 'x,z' naming columns {})",
           path, kCsvColumns);
  const std::vector<std::string> header = split(lines[0].second, ",");
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < header.size(); ++i) {
    std::string name = header[i];
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (name == "time") name = "t";
    const bool known = name == "frame" || name == "t" || name == "x" || name == "y" ||
                       name == "z" || name == "mask" || name == "mask_x" || name == "mask_y" ||
                       name == "mask_z";
    LF_CHECK(known, "{}:{}: unknown column '{}' in the header (expected some of: {})", path,
             lines[0].first, header[i], kCsvColumns);
    LF_CHECK(!col.count(name), "{}:{}: column '{}' appears twice in the header", path,
             lines[0].first, name);
    col[name] = i;
  }
  auto has = [&](const char* c) { return col.count(c) > 0; };
  LF_CHECK(has("x") && has("z"), "{}:{}: the header must name columns x and z (got '{}')", path,
           lines[0].first, lines[0].second);
  LF_CHECK(!(has("frame") && has("t")), "{}:{}: use either a 'frame' or a 't' column, not both",
           path, lines[0].first);
  const bool per_coord = has("mask_x") || has("mask_y") || has("mask_z");
  LF_CHECK(!(has("mask") && per_coord), "{}:{}: use either 'mask' or mask_x/mask_y/mask_z", path,
           lines[0].first);
  LF_CHECK(!(has("t") && (has("mask") || per_coord)),
           "{}:{}: waypoint files (column 't') take no mask columns", path, lines[0].first);
  LF_CHECK(!has("mask_y") || has("y"), "{}:{}: column mask_y needs a y column", path,
           lines[0].first);
  LF_CHECK(lines.size() >= 2, "{}: no data rows after the header (line {})", path, lines[0].first);

  const bool with_y = has("y");
  const int64_t width = with_y ? 3 : 2;
  std::vector<std::vector<double>> pts, masks;
  std::vector<double> key;  // frame or t values
  for (size_t r = 1; r < lines.size(); ++r) {
    const auto no = lines[r].first;  // not a structured binding: lambdas below capture it (C++17)
    const auto& line = lines[r].second;
    const std::vector<std::string> cells = split(line, ",");
    LF_CHECK(cells.size() == header.size(), "{}:{}: expected {} comma-separated values ({}), got {}",
             path, no, header.size(), lines[0].second, cells.size());
    auto num = [&](const char* name) {
      const std::string& cell = cells[col.at(name)];
      char* end = nullptr;
      const double v = cell.empty() ? NAN : std::strtod(cell.c_str(), &end);
      LF_CHECK(!cell.empty() && end == cell.c_str() + cell.size(),
               "{}:{}: column '{}' value '{}' is not a number", path, no, name, cell);
      LF_CHECK(std::isfinite(v), "{}:{}: column '{}' value '{}' is not a finite number", path, no,
               name, cell);
      return v;
    };
    auto flag = [&](const char* name) {
      const double v = num(name);
      LF_CHECK(v == 0 || v == 1, "{}:{}: column '{}' must be 0 or 1, got '{}'", path, no, name,
               cells[col.at(name)]);
      return v;
    };
    pts.push_back(with_y ? std::vector<double>{num("x"), num("y"), num("z")}
                         : std::vector<double>{num("x"), num("z")});
    if (has("mask")) {
      masks.push_back(std::vector<double>(width, flag("mask")));
    } else if (per_coord) {
      auto opt = [&](const char* name) { return has(name) ? flag(name) : 1.0; };
      masks.push_back(with_y ? std::vector<double>{opt("mask_x"), opt("mask_y"), opt("mask_z")}
                             : std::vector<double>{opt("mask_x"), opt("mask_z")});
    }
    if (has("frame")) {
      const double f = num("frame");
      LF_CHECK(f == std::floor(f) && f >= 0, "{}:{}: column 'frame' must be an integer >= 0, got {}",
               path, no, cells[col.at("frame")]);
      LF_CHECK(key.empty() || f > key.back(),
               "{}:{}: frames must be strictly increasing, got {} after {}", path, no, f,
               key.empty() ? 0.0 : key.back());
      key.push_back(f);
    } else if (has("t")) {
      const double t = num("t");
      LF_CHECK(key.empty() || t > key.back(),
               "{}:{}: times must be strictly increasing, got {} after {}", path, no, t,
               key.empty() ? 0.0 : key.back());
      key.push_back(t);
    }
  }
  const torch::Tensor p = to_tensor(pts, width);  // (N, 2 | 3)
  torch::Tensor mask;                              // (N, 2 | 3) bool or undefined
  if (!masks.empty()) mask = to_tensor(masks, width).to(torch::kBool);
  if (has("t")) {
    LF_CHECK(pts.size() >= 2, "{}: need at least 2 waypoints (rows), got {}", path, pts.size());
    return from_waypoints(torch::tensor(key, torch::kFloat64), p, frames, fps);
  }
  if (!has("frame")) {
    note_stretch(path, p.size(0), frames, notes);
    return from_dense(p, frames, mask);
  }

  // Sparse per-frame rows: listed frames constrained, the others masked out (holding the
  // previous listed point). No resampling: frame indices are absolute.
  const auto last = static_cast<int64_t>(key.back());
  if (frames == kNaturalLength) frames = last + 1;
  LF_CHECK(last < frames, "{}: frame {} is outside the generation of {} frames (0..{})", path,
           last, frames, frames - 1);
  const Trajectory listed = from_dense(p, kNaturalLength, mask);
  auto pa = listed.points.accessor<float, 2>();
  auto ma = listed.mask.accessor<bool, 2>();
  detail::Rows rows(static_cast<size_t>(frames));
  std::vector<std::array<bool, 3>> m(static_cast<size_t>(frames), {false, false, false});
  size_t next = 0;  // next listed row
  for (int64_t f = 0; f < frames; ++f) {
    if (next < key.size() && static_cast<int64_t>(key[next]) == f) {
      rows[f] = {pa[next][0], pa[next][1], pa[next][2]};
      m[f] = {ma[next][0], ma[next][1], ma[next][2]};
      ++next;
    } else {
      const size_t src = next == 0 ? 0 : next - 1;
      rows[f] = {pa[src][0], pa[src][1], pa[src][2]};
    }
  }
  return detail::make(rows, m);
}

// ---- JSON -------------------------------------------------------------------------------------

double json_number(const lf::io::Json& j, const std::string& path, const std::string& field) {
  LF_CHECK(j.is_number(), "{}: {} must be a number, got {}", path, field, j.dump(-1));
  return j.as_number();
}

torch::Tensor json_points(const lf::io::Json& j, const std::string& path) {
  LF_CHECK(j.is_array() && j.size() >= 1,
           "{}: \"points\" must be a non-empty array of [x, z] or [x, y, z] arrays", path);
  const size_t width = j[0].is_array() ? j[0].size() : 0;
  LF_CHECK(width == 2 || width == 3, "{}: \"points\"[0] must be [x, z] or [x, y, z], got {}", path,
           j[0].dump(-1));
  std::vector<std::vector<double>> rows;
  for (size_t i = 0; i < j.size(); ++i) {
    LF_CHECK(j[i].is_array() && j[i].size() == width,
             "{}: \"points\"[{}] must be an array of {} numbers like \"points\"[0], got {}", path,
             i, width, j[i].dump(-1));
    std::vector<double> row;
    for (size_t c = 0; c < width; ++c)
      row.push_back(json_number(j[i][c], path, fmt::format("\"points\"[{}][{}]", i, c)));
    rows.push_back(row);
  }
  return to_tensor(rows, static_cast<int64_t>(width));
}

bool json_flag(const lf::io::Json& j, const std::string& path, const std::string& field) {
  if (j.type() == lf::io::Json::Type::kBool) return j.as_bool();
  LF_CHECK(j.is_number() && (j.as_number() == 0 || j.as_number() == 1),
           "{}: {} must be true/false or 0/1, got {}", path, field, j.dump(-1));
  return j.as_number() == 1;
}

Trajectory read_json_file(const std::string& path, int64_t frames, double fps, std::vector<std::string>* notes) {
  const lf::io::Json root = lf::io::read_json(path);
  LF_CHECK(root.is_object(), "{}: expected a JSON object with keys {}", path, kJsonKeys);
  for (const auto& kv : root.as_object()) {
    const std::string& k = kv.first;
    LF_CHECK(k == "type" || k == "fps" || k == "points" || k == "times" || k == "speed" ||
                 k == "mask" || k == "zones",
             "{}: unknown key \"{}\" (expected some of: {})", path, k, kJsonKeys);
  }
  LF_CHECK(root.contains("type") && root.at("type").is_string(),
           "{}: \"type\" must be given as \"dense\", \"waypoints\" or \"polyline\"", path);
  const std::string type = root.at("type").as_string();
  LF_CHECK(type == "dense" || type == "waypoints" || type == "polyline",
           "{}: unknown \"type\" \"{}\" (expected \"dense\", \"waypoints\" or \"polyline\")", path,
           type);
  LF_CHECK(root.contains("points"), "{}: missing \"points\"", path);
  const torch::Tensor pts = json_points(root.at("points"), path);  // (N, 2 | 3)
  const auto n = static_cast<size_t>(pts.size(0));
  auto only_for = [&](const char* key, const std::string& which) {
    LF_CHECK(!root.contains(key) || type == which, "{}: \"{}\" is only valid for type \"{}\"",
             path, key, which);
  };
  only_for("times", "waypoints");
  only_for("speed", "polyline");
  only_for("mask", "dense");
  if (root.contains("fps")) {
    LF_CHECK(type != "dense",
             "{}: \"fps\" is not used by type \"dense\" (its rows are stretched to the generation "
             "length); remove it",
             path);
    fps = json_number(root.at("fps"), path, "\"fps\"");
    LF_CHECK(std::isfinite(fps) && fps > 0, "{}: \"fps\" must be > 0, got {}", path, fps);
  }
  if (type == "waypoints") {
    LF_CHECK(root.contains("times"), "{}: type \"waypoints\" needs \"times\" (seconds)", path);
    const auto& jt = root.at("times");
    LF_CHECK(jt.is_array() && jt.size() == n,
             "{}: \"times\" must be an array of {} numbers (one per point), got {}", path, n,
             jt.is_array() ? fmt::format("{} entries", jt.size()) : jt.dump(-1));
    LF_CHECK(n >= 2, "{}: need at least 2 waypoints in \"points\", got {}", path, n);
    std::vector<double> t;
    for (size_t i = 0; i < n; ++i) {
      t.push_back(json_number(jt[i], path, fmt::format("\"times\"[{}]", i)));
      LF_CHECK(i == 0 || t[i] > t[i - 1],
               "{}: \"times\" must be strictly increasing, got times[{}] = {} after {}", path, i,
               t[i], i == 0 ? 0.0 : t[i - 1]);
    }
    return from_waypoints(torch::tensor(t, torch::kFloat64), pts, frames, fps);
  }
  if (type == "polyline") {
    LF_CHECK(root.contains("speed"), "{}: type \"polyline\" needs \"speed\" (metres/second)",
             path);
    const double speed = json_number(root.at("speed"), path, "\"speed\"");
    LF_CHECK(speed > 0, "{}: \"speed\" must be > 0 metres/second, got {}", path, speed);
    LF_CHECK(n >= 2, "{}: need at least 2 polyline points in \"points\", got {}", path, n);
    return from_polyline(pts, speed, frames, fps);
  }
  torch::Tensor mask;
  if (root.contains("mask")) {
    const auto& jm = root.at("mask");
    LF_CHECK(jm.is_array() && jm.size() == n,
             "{}: \"mask\" must be an array of {} entries (one per point)", path, n);
    const bool per_coord = jm[0].is_array();
    const int64_t width = per_coord ? pts.size(1) : 1;
    mask = torch::empty({static_cast<int64_t>(n), width}, torch::kBool);
    for (size_t i = 0; i < n; ++i) {
      LF_CHECK(jm[i].is_array() == per_coord &&
                   (!per_coord || jm[i].size() == static_cast<size_t>(width)),
               "{}: \"mask\"[{}] must be {} like \"mask\"[0], got {}", path, i,
               per_coord ? fmt::format("an array of {} flags", width) : "a flag", jm[i].dump(-1));
      for (int64_t c = 0; c < width; ++c)
        mask[i][c] = json_flag(per_coord ? jm[i][c] : jm[i], path, fmt::format("\"mask\"[{}]", i));
    }
    if (!per_coord) mask = mask.squeeze(1);
  }
  note_stretch(path, pts.size(0), frames, notes);
  return from_dense(pts, frames, mask);
}

// ---- NPY --------------------------------------------------------------------------------------

Trajectory read_npy_file(const std::string& path, int64_t frames, int64_t person, std::vector<std::string>* notes) {
  const torch::Tensor a = lf::io::read_npy(path);
  LF_CHECK(a.is_floating_point(), "{}: expected float32 or float64 data, got {}", path,
           std::string(c10::toString(a.scalar_type())));
  const int64_t D = lf::motion::kFeatDim;
  // A motion (lf generate's motion.npy, or a dataset sample): the root path of one person.
  if (a.dim() == 2 && a.size(1) == D) {
    note_stretch(path, a.size(0), frames, notes);
    Trajectory t = from_motion(a);
    return frames == kNaturalLength ? t : resample(t, frames);
  }
  if (a.dim() == 3 && a.size(1) == 2 && a.size(2) == D) {
    LF_CHECK(person == 0 || person == 1, "{}: person: got {}, expected 0 or 1", path, person);
    note_stretch(path, a.size(0), frames, notes);
    Trajectory t = from_motion(a.select(1, person));  // (T, 262)
    return frames == kNaturalLength ? t : resample(t, frames);
  }
  LF_CHECK(a.dim() == 2 && (a.size(1) == 2 || a.size(1) == 3) && a.size(0) >= 1,
           "{}: expected an (N, 2) [x, z] or (N, 3) [x, y, z] path, or a (T, 262) / (T, 2, 262) motion, got shape {}",
           path, lf::detail::shape_str(a.sizes().vec()));
  note_stretch(path, a.size(0), frames, notes);
  return from_dense(a, frames);
}

}  // namespace

Trajectory read_trajectory(const std::string& path, int64_t frames, double fps, int64_t person,
                           std::vector<std::string>* notes) {
  const size_t dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  LF_CHECK(ext == "csv" || ext == "json" || ext == "npy",
           "{}: unknown trajectory file type '.{}' (expected .csv, .json or .npy)", path, ext);
  try {
    Trajectory t = ext == "csv"    ? read_csv(path, frames, fps, notes)
                   : ext == "json" ? read_json_file(path, frames, fps, notes)
                                   : read_npy_file(path, frames, person, notes);
    check_target(t, frames, fps, path);
    t.zones = ext == "csv" ? csv_zones(path) : ext == "json" ? json_zones(path) : std::vector<std::string>{};
    return t;
  } catch (const lf::Error& e) {
    const std::string what = e.what();
    if (what.find(path) != std::string::npos) throw;
    throw lf::Error(path + ": " + what);  // a constructor's error: name the file
  }
}

void write_trajectory_csv(const std::string& path, const Trajectory& traj) {
  LF_CHECK_SHAPE(traj.points, {-1, 3}, "write_trajectory_csv: points");
  LF_CHECK_SHAPE(traj.mask, {traj.points.size(0), 3}, "write_trajectory_csv: mask");
  const auto p = traj.points.to(torch::kCPU, torch::kFloat32).contiguous();
  const auto m = traj.mask.to(torch::kCPU, torch::kBool).contiguous();
  const auto pa = p.accessor<float, 2>();
  const auto ma = m.accessor<bool, 2>();
  std::string out = "frame,x,y,z,mask_x,mask_y,mask_z\n";
  for (int64_t i = 0; i < p.size(0); ++i)
    out += fmt::format("{},{:.9g},{:.9g},{:.9g},{:d},{:d},{:d}\n", i, pa[i][0], pa[i][1], pa[i][2],
                       static_cast<int>(ma[i][0]), static_cast<int>(ma[i][1]),
                       static_cast<int>(ma[i][2]));
  lf::io::write_file_atomic(path, out);
}

}  // namespace lf::guidance
