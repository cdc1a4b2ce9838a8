// lf/io/sha256.h — SHA-256 (FIPS 180-4) of a byte string or a file, as lowercase hex: what
// `sha256sum` prints. Used to check golden sets against their SHA256SUMS and downloads against a
// published digest. No external dependency (Debian's allowed packages have no hash library).
#pragma once

#include <string>

namespace lf::io {

/// Lowercase hex SHA-256 of `bytes`.
std::string sha256_hex(const std::string& bytes);
/// Lowercase hex SHA-256 of the file at `path` (read in chunks); lf::Error naming it if unreadable.
std::string sha256_file(const std::string& path);

}  // namespace lf::io
