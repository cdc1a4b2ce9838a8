// lf/io/tar.cpp — ustar / GNU tar member parsing (see tar.h).
#include "lf/io/tar.h"

#include <cstdint>

#include "lf/core/error.h"

namespace lf::io {
namespace {

constexpr size_t kBlock = 512;
// ustar header fields: offset, length.
constexpr size_t kNameOff = 0, kNameLen = 100;
constexpr size_t kSizeOff = 124, kSizeLen = 12;
constexpr size_t kChksumOff = 148, kChksumLen = 8;
constexpr size_t kTypeOff = 156;
constexpr size_t kMagicOff = 257;
constexpr size_t kPrefixOff = 345, kPrefixLen = 155;
constexpr char kTypeFile = '0', kTypeFileOld = '\0', kTypeContiguous = '7', kTypeGnuLongName = 'L';
constexpr char kTypePaxLocal = 'x', kTypePaxGlobal = 'g';

std::string field(const char* h, size_t off, size_t len) {
  size_t n = 0;
  while (n < len && h[off + n] != '\0') ++n;
  return std::string(h + off, n);
}

/// Octal number field (spaces / NULs around it allowed); -1 when malformed.
int64_t octal(const char* h, size_t off, size_t len) {
  int64_t v = 0;
  bool digits = false;
  for (size_t i = 0; i < len; ++i) {
    const char c = h[off + i];
    if (c == '\0' || c == ' ') {
      if (digits) break;
      continue;
    }
    if (c < '0' || c > '7') return -1;
    v = v * 8 + (c - '0');
    digits = true;
    if (v > (int64_t{1} << 40)) return -1;
  }
  return digits ? v : -1;
}

bool all_zero(const char* h) {
  for (size_t i = 0; i < kBlock; ++i)
    if (h[i] != '\0') return false;
  return true;
}

}  // namespace

std::vector<TarEntry> read_tar(const std::string& bytes, const std::string& name) {
  std::vector<TarEntry> out;
  size_t pos = 0;
  int64_t member = 0;
  std::string long_name;
  while (true) {
    LF_CHECK(pos + kBlock <= bytes.size(), "{}: tar archive ends inside member {} (no end-of-archive marker; "
             "truncated download?)", name, member);
    const char* h = bytes.data() + pos;
    if (all_zero(h)) return out;  // end-of-archive marker (the second zero block is not required)
    int64_t sum = 0;
    for (size_t i = 0; i < kBlock; ++i)
      sum += (i >= kChksumOff && i < kChksumOff + kChksumLen) ? ' ' : static_cast<unsigned char>(h[i]);
    const int64_t stored = octal(h, kChksumOff, kChksumLen);
    LF_CHECK(stored == sum, "{}: tar member {} at byte {}: header checksum {} does not match {} (not a tar file, or "
             "damaged)", name, member, pos, stored, sum);
    const int64_t size = octal(h, kSizeOff, kSizeLen);
    LF_CHECK(size >= 0, "{}: tar member {}: size field is not an octal number", name, member);
    const size_t data = pos + kBlock;
    LF_CHECK(data + static_cast<size_t>(size) <= bytes.size(), "{}: tar member {} ('{}') claims {} bytes but the "
             "archive ends after {} (truncated)", name, member, field(h, kNameOff, kNameLen), size,
             bytes.size() - data);
    const char type = h[kTypeOff];
    std::string path = field(h, kNameOff, kNameLen);
    if (bytes.compare(pos + kMagicOff, 5, "ustar") == 0) {
      const auto prefix = field(h, kPrefixOff, kPrefixLen);
      if (!prefix.empty()) path = prefix + "/" + path;
    }
    const std::string content = bytes.substr(data, static_cast<size_t>(size));
    if (type == kTypeGnuLongName) {
      long_name = field(content.c_str(), 0, content.size());
    } else if (type != kTypePaxLocal && type != kTypePaxGlobal) {
      if (!long_name.empty()) path = long_name;
      long_name.clear();
      if (type == kTypeFile || type == kTypeFileOld || type == kTypeContiguous) out.push_back({path, content});
    }
    pos = data + (static_cast<size_t>(size) + kBlock - 1) / kBlock * kBlock;
    ++member;
  }
}

}  // namespace lf::io
