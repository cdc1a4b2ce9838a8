// lf/core/strings.h — the small string helpers every text parser of lf shares (config lists,
// CSV rows, grid specs, caption files): trimming, splitting on a separator and joining.
#pragma once

#include <string>
#include <vector>

namespace lf {

/// `s` without leading and trailing whitespace (std::isspace).
std::string trim(const std::string& s);

/// Splits `s` at every occurrence of `sep` (non-empty): "a,b,,c" -> {"a", "b", "", "c"}; "" -> {""}.
/// Empty items are kept so callers can name them in errors; each item is trimmed when trim_items.
std::vector<std::string> split(const std::string& s, const std::string& sep, bool trim_items = true);

/// The items of `v` separated by `sep`: {"a", "b"} -> "a, b"; {} -> "".
std::string join(const std::vector<std::string>& v, const std::string& sep = ", ");

}  // namespace lf
