// lf/io/atomic_file.h — every file lf writes goes through here: write to "<path>.tmp.<pid>",
// flush, then rename into place, so an error or a crash never leaves a partial output behind.
#pragma once

#include <string>

namespace lf::io {

/// Writes `bytes` to `path` atomically; creates missing parent directories. Throws lf::Error.
void write_file_atomic(const std::string& path, const std::string& bytes);

/// Reads a whole file; throws lf::Error naming the path if it cannot be opened.
std::string read_file(const std::string& path);

}  // namespace lf::io
