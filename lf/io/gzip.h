// lf/io/gzip.h — whole-file gzip reading through zlib: the compressed mocap of ../shared/data
// (Bandai-Namco `.bvh.gz`, the SBU `.tar.gz`) and CLIP's BPE vocabulary. A file that does not start
// with the gzip magic bytes is returned as it is, so readers accept plain and compressed files alike.
#pragma once

#include <string>

namespace lf::io {

/// True when `bytes` starts with the gzip magic 0x1f 0x8b.
bool is_gzip(const std::string& bytes);

/// Decompresses a whole gzip stream held in memory (concatenated members included); `name`
/// stands for the file in errors. lf::Error "<name>: corrupt or truncated gzip data (...)".
std::string gunzip(const std::string& bytes, const std::string& name);

/// Reads `path`; gzip data (by its magic bytes, whatever the file name) is decompressed.
/// lf::Error naming the path when it cannot be opened or the gzip stream is damaged.
std::string read_file_maybe_gzip(const std::string& path);

}  // namespace lf::io
