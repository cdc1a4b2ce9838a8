// lf/io/tar.h — reading POSIX tar archives (ustar and GNU long names) held in memory, e.g. the SBU
// Kinect Interaction `sbu_skeleton_pos.tar.gz` of ../shared/data (gunzip it with lf/io/gzip.h), so
// that lf reads the archive as it is published instead of asking users to unpack it.
#pragma once

#include <string>
#include <vector>

namespace lf::io {

struct TarEntry {
  std::string path;     ///< member name ("prefix/name" for ustar), as stored
  std::string content;  ///< file bytes
};

/// Regular-file members of a tar archive, in archive order (directories, links and other
/// special members are skipped). `name` stands for the archive in errors: a bad header checksum,
/// a size field that is not octal or runs past the end, or an archive without its end marker is
/// one lf::Error "<name>: tar member <i> ...".
std::vector<TarEntry> read_tar(const std::string& bytes, const std::string& name);

}  // namespace lf::io
