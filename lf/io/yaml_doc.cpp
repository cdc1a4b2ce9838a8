#include "lf/io/yaml_doc.h"

#include <yaml-cpp/yaml.h>

#include <fmt/format.h>

#include "lf/core/error.h"

namespace lf::io {

struct YamlDoc::Impl {
  YAML::Node root;
};

YamlDoc::~YamlDoc() = default;
YamlDoc::YamlDoc(YamlDoc&&) noexcept = default;

YamlDoc YamlDoc::load(const std::string& path) {
  YamlDoc d;
  d.path_ = path;
  d.impl_ = std::make_unique<Impl>();
  try {
    d.impl_->root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw Error(fmt::format("{}: cannot open YAML file", path));
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}:{}: YAML syntax error: {}", path, e.mark.line + 1, e.msg));
  }
  return d;
}

namespace {

YAML::Node find(const YAML::Node& root, const std::string& dotted) {
  YAML::Node cur = root;
  size_t start = 0;
  while (start <= dotted.size()) {
    size_t dot = dotted.find('.', start);
    std::string part = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!cur.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    YAML::Node next = cur[part];
    if (!next.IsDefined()) return next;
    cur.reset(next);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return cur;
}

template <typename T>
T as(const YAML::Node& n, const std::string& path, const std::string& key, const char* what) {
  LF_CHECK(n.IsDefined() && !n.IsNull(), "{}: {}: missing, expected {}", path, key, what);
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw Error(fmt::format("{}:{}: {}: got '{}', expected {}", path, n.Mark().line + 1, key,
                            n.IsScalar() ? n.Scalar() : std::string("<non-scalar>"), what));
  }
}

}  // namespace

bool YamlDoc::has(const std::string& dotted) const {
  auto n = find(impl_->root, dotted);
  return n.IsDefined() && !n.IsNull();
}

int64_t YamlDoc::get_int(const std::string& k) const { return as<int64_t>(find(impl_->root, k), path_, k, "an integer"); }
double YamlDoc::get_double(const std::string& k) const { return as<double>(find(impl_->root, k), path_, k, "a number"); }
std::string YamlDoc::get_string(const std::string& k) const {
  return as<std::string>(find(impl_->root, k), path_, k, "a string");
}
bool YamlDoc::get_bool(const std::string& k) const { return as<bool>(find(impl_->root, k), path_, k, "true or false"); }
std::vector<int64_t> YamlDoc::get_int_list(const std::string& k) const {
  return as<std::vector<int64_t>>(find(impl_->root, k), path_, k, "a list of integers");
}
std::vector<std::string> YamlDoc::get_string_list(const std::string& k) const {
  return as<std::vector<std::string>>(find(impl_->root, k), path_, k, "a list of strings");
}

}  // namespace lf::io
