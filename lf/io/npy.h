// lf/io/npy.h — NPY reader/writer used for every array in lf.
//
// Reads format versions 1.0, 2.0 and 3.0, C order, dtypes <f4 <f8 <i4 <i8 <u1 |u1 |b1 (and <i2
// <u2 <f2 via widening is not supported: clear error). Writes version 1.0 (2.0 when the header
// needs it). Errors (lf::Error) name the file and what is wrong: bad magic, unsupported version,
// Fortran order, big-endian or unsupported dtype, malformed header, truncated data, shape mismatch.
// Writes go to "<path>.tmp.<pid>" and are renamed into place, so no partial file is left behind.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

namespace lf::io {

struct NpyHeader {
  std::string descr;             ///< e.g. "<f4"
  bool fortran_order = false;
  std::vector<int64_t> shape;
  int major = 1, minor = 0;      ///< format version read
  size_t data_offset = 0;        ///< byte offset of the array data
};

/// Parses only the header of an NPY file (cheap).
NpyHeader read_npy_header(const std::string& path);

/// Reads an NPY file into a CPU tensor of the matching dtype (f4->float32, f8->float64,
/// i4->int32, i8->int64, u1->uint8, b1->bool).
torch::Tensor read_npy(const std::string& path);

/// Reads and checks the shape (-1 = any size on that axis); error names the file.
torch::Tensor read_npy(const std::string& path, std::initializer_list<int64_t> expected_shape);

/// Writes a tensor (any supported dtype, made contiguous on CPU) atomically.
void write_npy(const std::string& path, const torch::Tensor& t);

/// Parses an NPY byte buffer (the whole file in memory); `name` is used in errors.
torch::Tensor parse_npy(const std::string& bytes, const std::string& name);
/// Serialises a tensor to NPY bytes.
std::string serialize_npy(const torch::Tensor& t);

}  // namespace lf::io
