// lf/core/error.h — the two error tiers of lf. Both throw; nothing in lf/ calls exit() or abort().
//
//   LF_CHECK(cond, "fmt {}", args...)    user / config / input errors. The message must name the
//                                        file or key, the value given and what was expected.
//   LF_INTERNAL_ASSERT(cond, "fmt", ...) invariants that should never fire unless lf has a bug.
//   LF_CHECK_SHAPE(t, {B, T, D}, "what") shape check with expected and actual sizes; -1 = any.
//
// Only apps/ turn these exceptions into exit codes (see docs/cli.md).
#pragma once

#include <fmt/format.h>

#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

namespace lf {

/// A problem with what the user gave us (file, flag, config value, data). Exit code 2 in apps.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// A broken invariant inside lf: a bug. Exit code 3 in apps.
class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& what) : std::logic_error(what) {}
};

namespace detail {
[[noreturn]] void throw_internal(const char* file, int line, const char* cond, const std::string& msg);
std::string shape_str(const std::vector<int64_t>& s);
}  // namespace detail

}  // namespace lf

#define LF_CHECK(cond, ...)                                   \
  do {                                                        \
    if (!(cond)) throw ::lf::Error(::fmt::format(__VA_ARGS__)); \
  } while (0)

#define LF_INTERNAL_ASSERT(cond, ...)                                                          \
  do {                                                                                         \
    if (!(cond)) ::lf::detail::throw_internal(__FILE__, __LINE__, #cond, ::fmt::format(__VA_ARGS__)); \
  } while (0)

/// Checks a tensor's sizes against `expected` (use -1 for "any"). `what` names the tensor.
#define LF_CHECK_SHAPE(tensor, ...) ::lf::check_shape((tensor).sizes().vec(), __VA_ARGS__)

namespace lf {
/// Throws lf::Error "<what>: expected shape (a, b, c), got (x, y)" unless sizes match (-1 = any).
void check_shape(const std::vector<int64_t>& actual, std::initializer_list<int64_t> expected,
                 const std::string& what);
}  // namespace lf
