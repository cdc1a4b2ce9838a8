#include "lf/io/checkpoint.h"

#include <torch/script.h>
#include <unistd.h>

#include <filesystem>
#include <set>
#include <unordered_map>

#include "lf/core/error.h"
#include "lf/core/shapes.h"
#include "lf/core/strings.h"

namespace fs = std::filesystem;

namespace lf::io {
namespace {

constexpr const char* kTensorsAttr = "tensors";
constexpr const char* kMetaAttr = "meta";
constexpr const char* kArchiveClass = "__torch__.lf.TensorArchive";

torch::jit::Module load_archive_module(const std::string& path) {
  LF_CHECK(fs::is_regular_file(path), "{}: no such tensor archive (convert a checkpoint with "
           "scripts/convert_intergen.py IN.ckpt OUT.pt)", path);
  try {
    return torch::jit::load(path, torch::kCPU);
  } catch (const c10::Error& e) {
    std::string what = e.what_without_backtrace();
    throw Error(fmt::format("{}: not a TorchScript tensor archive ({})", path, what.substr(0, what.find('\n'))));
  }
}

}  // namespace

TensorMap load_tensor_archive(const std::string& path) {
  torch::jit::Module m = load_archive_module(path);
  LF_CHECK(m.hasattr(kTensorsAttr), "{}: archive has no '{}' attribute (expected Dict[str, Tensor]; "
           "was it written by scripts/convert_intergen.py?)", path, kTensorsAttr);
  c10::IValue v = m.attr(kTensorsAttr);
  LF_CHECK(v.isGenericDict(), "{}: attribute '{}' is a {}, expected Dict[str, Tensor]", path, kTensorsAttr,
           v.tagKind());
  TensorMap out;
  for (const auto& entry : v.toGenericDict()) {
    LF_CHECK(entry.key().isString() && entry.value().isTensor(),
             "{}: attribute '{}' holds a non (str -> Tensor) entry", path, kTensorsAttr);
    out.emplace_back(entry.key().toStringRef(), entry.value().toTensor());
  }
  return out;
}

std::string load_tensor_archive_meta(const std::string& path) {
  torch::jit::Module m = load_archive_module(path);
  if (!m.hasattr(kMetaAttr)) return "";
  c10::IValue v = m.attr(kMetaAttr);
  return v.isString() ? v.toStringRef() : "";
}

Json load_tensor_archive_json(const std::string& path) {
  const std::string text = load_tensor_archive_meta(path);
  if (text.empty() || text.front() != '{') return Json();
  try {
    return parse_json(text, path);
  } catch (const Error& e) {
    throw Error(fmt::format("{}: the archive's metadata is not valid JSON (a damaged or hand-edited archive; "
                            "re-download or re-convert it): {}", path, e.what()));
  }
}

void save_tensor_archive(const std::string& path, const TensorMap& tensors, const std::string& meta_json) {
  c10::impl::GenericDict dict(c10::StringType::get(), c10::TensorType::get());
  for (const auto& [name, t] : tensors) {
    LF_CHECK(t.defined(), "save_tensor_archive {}: tensor '{}' is undefined", path, name);
    LF_CHECK(!dict.contains(name), "save_tensor_archive {}: duplicate tensor name '{}'", path, name);
    // (detach + CPU + own storage: shared buffers such as the PE table are stored once each)
    dict.insert(name, t.detach().to(torch::kCPU).clone().contiguous());
  }
  torch::jit::Module m(kArchiveClass);
  m.register_attribute(kTensorsAttr, c10::DictType::create(c10::StringType::get(), c10::TensorType::get()), dict);
  m.register_attribute(kMetaAttr, c10::StringType::get(), meta_json);

  fs::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  try {
    m.save(tmp);
  } catch (const c10::Error& e) {
    fs::remove(tmp, ec);
    std::string what = e.what_without_backtrace();
    throw Error(fmt::format("{}: cannot write tensor archive ({})", path, what.substr(0, what.find('\n'))));
  }
  fs::rename(tmp, p, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(fmt::format("{}: cannot move the finished archive into place ({})", path, ec.message()));
  }
}

TensorMap module_state(const torch::nn::Module& m) {
  TensorMap out;
  for (const auto& kv : m.named_parameters(/*recurse=*/true)) out.emplace_back(kv.key(), kv.value());
  for (const auto& kv : m.named_buffers(/*recurse=*/true)) out.emplace_back(kv.key(), kv.value());
  return out;
}

std::string LoadReport::describe() const {
  std::string s;
  if (!missing.empty()) s += fmt::format("  {} missing (in the module, not in the checkpoint): {}\n", missing.size(), join(missing));
  if (!unexpected.empty())
    s += fmt::format("  {} unexpected (in the checkpoint, not in the module): {}\n", unexpected.size(), join(unexpected));
  if (!mismatched.empty()) s += fmt::format("  {} wrongly shaped: {}\n", mismatched.size(), join(mismatched));
  return s;
}

LoadReport load_state_dict(torch::nn::Module& m, const TensorMap& sd, bool strict) {
  TensorMap targets = module_state(m);
  std::unordered_map<std::string, size_t> source_index;
  LoadReport report;
  for (size_t i = 0; i < sd.size(); ++i) {
    const bool fresh = source_index.emplace(sd[i].first, i).second;
    LF_CHECK(fresh, "load_state_dict: checkpoint has tensor '{}' twice", sd[i].first);
  }
  std::set<std::string> target_names;
  std::vector<std::pair<torch::Tensor, torch::Tensor>> copies;  // (dst, src)
  for (const auto& [name, dst] : targets) {
    target_names.insert(name);
    auto it = source_index.find(name);
    if (it == source_index.end()) {
      report.missing.push_back(name);
      continue;
    }
    const torch::Tensor& src = sd[it->second].second;
    const bool float_ok = src.is_floating_point() == dst.is_floating_point();
    if (!src.defined() || src.sizes() != dst.sizes() || !float_ok) {
      report.mismatched.push_back(fmt::format("{}: checkpoint {} {} vs module {} {}", name,
                                              src.defined() ? shape_of(src) : "undefined",
                                              src.defined() ? std::string(c10::toString(src.scalar_type())) : "",
                                              shape_of(dst), c10::toString(dst.scalar_type())));
      continue;
    }
    copies.emplace_back(dst, src);
  }
  for (const auto& [name, t] : sd)
    if (!target_names.count(name)) report.unexpected.push_back(name);

  if (strict && !report.ok())
    throw Error("load_state_dict (strict): the checkpoint does not match the module:\n" + report.describe());
  torch::NoGradGuard no_grad;
  for (auto& [dst, src] : copies) dst.copy_(src);
  report.loaded = static_cast<int64_t>(copies.size());
  return report;
}

}  // namespace lf::io
