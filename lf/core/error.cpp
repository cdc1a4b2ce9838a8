#include "lf/core/error.h"

namespace lf {
namespace detail {

void throw_internal(const char* file, int line, const char* cond, const std::string& msg) {
  throw InternalError(fmt::format("internal error (a bug in lf) at {}:{}: `{}` failed: {}", file,
                                  line, cond, msg));
}

std::string shape_str(const std::vector<int64_t>& s) {
  std::string out = "(";
  for (size_t i = 0; i < s.size(); ++i) {
    if (i) out += ", ";
    out += s[i] < 0 ? std::string("*") : std::to_string(s[i]);
  }
  return out + ")";
}

}  // namespace detail

void check_shape(const std::vector<int64_t>& actual, std::initializer_list<int64_t> expected,
                 const std::string& what) {
  std::vector<int64_t> exp(expected);
  bool ok = actual.size() == exp.size();
  for (size_t i = 0; ok && i < exp.size(); ++i) ok = exp[i] < 0 || exp[i] == actual[i];
  LF_CHECK(ok, "{}: expected shape {}, got {}", what, detail::shape_str(exp),
           detail::shape_str(actual));
}

}  // namespace lf
