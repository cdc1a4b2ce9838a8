// lf/io/yaml_doc.h — read-only, schema-free access to a YAML file by dotted path, for foreign
// files whose keys lf does not own (the reference goldens' config.yaml with InterGen's key names).
// lf's own configs use lf/io/yaml_config.h (typed field lists, unknown keys are errors) instead.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lf::io {

class YamlDoc {
 public:
  /// Parses the file; a parse error is an lf::Error naming file and line.
  static YamlDoc load(const std::string& path);
  ~YamlDoc();
  YamlDoc(YamlDoc&&) noexcept;

  bool has(const std::string& dotted) const;
  // Typed getters: a missing key or wrong type is an lf::Error "<file>:<line>: <key>: expected ...".
  int64_t get_int(const std::string& dotted) const;
  double get_double(const std::string& dotted) const;
  std::string get_string(const std::string& dotted) const;
  bool get_bool(const std::string& dotted) const;
  std::vector<int64_t> get_int_list(const std::string& dotted) const;
  std::vector<std::string> get_string_list(const std::string& dotted) const;
  // With defaults when the key is absent.
  int64_t get_int(const std::string& dotted, int64_t def) const { return has(dotted) ? get_int(dotted) : def; }
  double get_double(const std::string& dotted, double def) const { return has(dotted) ? get_double(dotted) : def; }
  std::string get_string(const std::string& dotted, const std::string& def) const {
    return has(dotted) ? get_string(dotted) : def;
  }
  const std::string& path() const { return path_; }

 private:
  YamlDoc() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
};

}  // namespace lf::io
