// lf/io/gzip.cpp — zlib inflate of whole gzip streams (see gzip.h).
#include "lf/io/gzip.h"

#include <zlib.h>

#include <limits>
#include <vector>

#include "lf/core/error.h"
#include "lf/io/atomic_file.h"

namespace lf::io {
namespace {
constexpr size_t kChunk = 1 << 16;
constexpr int kGzipWindowBits = 15 + 16;  ///< 32 KiB window, gzip header and trailer (zlib's inflateInit2)
}  // namespace

bool is_gzip(const std::string& bytes) {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
         static_cast<unsigned char>(bytes[1]) == 0x8b;
}

std::string gunzip(const std::string& bytes, const std::string& name) {
  LF_CHECK(is_gzip(bytes), "{}: not gzip data (the file does not start with the gzip magic bytes)", name);
  LF_CHECK(bytes.size() <= std::numeric_limits<uInt>::max(), "{}: gzip file too large ({} bytes)", name, bytes.size());
  std::string out;
  std::vector<char> buf(kChunk);
  size_t pos = 0;
  // One inflate run per gzip member (gzip files may hold several, concatenated).
  while (pos < bytes.size()) {
    z_stream zs{};
    LF_CHECK(inflateInit2(&zs, kGzipWindowBits) == Z_OK, "{}: zlib could not start inflating", name);
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data() + pos));
    zs.avail_in = static_cast<uInt>(bytes.size() - pos);
    int rc = Z_OK;
    while (rc != Z_STREAM_END) {
      zs.next_out = reinterpret_cast<Bytef*>(buf.data());
      zs.avail_out = static_cast<uInt>(buf.size());
      rc = inflate(&zs, Z_NO_FLUSH);
      if (rc != Z_OK && rc != Z_STREAM_END) {
        const std::string msg = zs.msg ? zs.msg : (rc == Z_BUF_ERROR ? "unexpected end of data" : "inflate failed");
        inflateEnd(&zs);
        LF_CHECK(false, "{}: corrupt or truncated gzip data ({}, after {} bytes of output)", name, msg, out.size());
      }
      out.append(buf.data(), buf.size() - zs.avail_out);
    }
    pos = bytes.size() - zs.avail_in;
    inflateEnd(&zs);
    // Trailing zero padding after the last member is allowed (some tools write it).
    while (pos < bytes.size() && bytes[pos] == '\0') ++pos;
    if (pos < bytes.size())
      LF_CHECK(is_gzip(bytes.substr(pos, 2)), "{}: {} bytes of trailing garbage after the gzip data", name,
               bytes.size() - pos);
  }
  return out;
}

std::string read_file_maybe_gzip(const std::string& path) {
  auto bytes = read_file(path);
  return is_gzip(bytes) ? gunzip(bytes, path) : bytes;
}

}  // namespace lf::io
