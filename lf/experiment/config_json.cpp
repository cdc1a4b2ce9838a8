#include "lf/experiment/config_json.h"

namespace lf::experiment {
namespace {

class JsonVisitor : public FieldVisitor {
 public:
  io::Json out = io::Json::object();
  void field(const char* k, bool& v, const FieldMeta&) override { out.set(k, io::Json(v)); }
  void field(const char* k, int64_t& v, const FieldMeta&) override { out.set(k, io::Json(v)); }
  void field(const char* k, double& v, const FieldMeta&) override { out.set(k, io::Json(v)); }
  void field(const char* k, std::string& v, const FieldMeta&) override { out.set(k, io::Json(v)); }
  void field(const char* k, std::vector<int64_t>& v, const FieldMeta&) override { out.set(k, io::Json::array_of(v)); }
  void field(const char* k, std::vector<double>& v, const FieldMeta&) override { out.set(k, io::Json::array_of(v)); }
  void field(const char* k, std::vector<std::string>& v, const FieldMeta&) override {
    out.set(k, io::Json::array_of(v));
  }
  void group(const char* k, Config& sub, const std::string&) override { out.set(k, config_to_json(sub)); }
};

}  // namespace

io::Json config_to_json(Config& cfg) {
  JsonVisitor v;
  cfg.visit_fields(v);
  return v.out;
}

}  // namespace lf::experiment
