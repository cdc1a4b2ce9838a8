#include "lf/io/npy.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

#include "lf/core/error.h"
#include "lf/io/atomic_file.h"

namespace lf::io {
namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr size_t kMagicLen = 6;
constexpr size_t kAlign = 64;  // header padded so the data starts on a 64-byte boundary

struct DType {
  const char* descr;
  torch::ScalarType type;
  size_t size;
};
const DType kTypes[] = {{"<f4", torch::kFloat32, 4}, {"<f8", torch::kFloat64, 8},
                        {"<i4", torch::kInt32, 4},   {"<i8", torch::kInt64, 8},
                        {"|u1", torch::kUInt8, 1},   {"<u1", torch::kUInt8, 1},
                        {"|i1", torch::kInt8, 1},    {"|b1", torch::kBool, 1}};

const DType* find_dtype(const std::string& d) {
  for (const auto& t : kTypes)
    if (d == t.descr) return &t;
  return nullptr;
}

const DType& dtype_for(torch::ScalarType s) {
  for (const auto& t : kTypes)
    if (t.type == s && std::string(t.descr) != "<u1") return t;
  throw Error(fmt::format("write_npy: unsupported tensor dtype {} (supported: float32, float64, "
                          "int32, int64, uint8, int8, bool)", c10::toString(s)));
}

// Tiny parser for the Python-literal header dict: {'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), }
std::string dict_value(const std::string& h, const std::string& key, const std::string& name) {
  auto k = h.find("'" + key + "'");
  if (k == std::string::npos) k = h.find("\"" + key + "\"");
  LF_CHECK(k != std::string::npos, "{}: malformed NPY header, key '{}' missing: {}", name, key, h);
  auto colon = h.find(':', k);
  LF_CHECK(colon != std::string::npos, "{}: malformed NPY header near '{}'", name, key);
  size_t i = colon + 1;
  while (i < h.size() && h[i] == ' ') ++i;
  LF_CHECK(i < h.size(), "{}: malformed NPY header near '{}'", name, key);
  if (h[i] == '\'' || h[i] == '"') {
    auto end = h.find(h[i], i + 1);
    LF_CHECK(end != std::string::npos, "{}: malformed NPY header string for '{}'", name, key);
    return h.substr(i + 1, end - i - 1);
  }
  if (h[i] == '(') {
    auto end = h.find(')', i);
    LF_CHECK(end != std::string::npos, "{}: malformed NPY header shape tuple", name);
    return h.substr(i, end - i + 1);
  }
  auto end = h.find_first_of(",}", i);
  std::string v = h.substr(i, end == std::string::npos ? std::string::npos : end - i);
  while (!v.empty() && v.back() == ' ') v.pop_back();
  return v;
}

std::vector<int64_t> parse_shape(const std::string& tuple, const std::string& name) {
  std::vector<int64_t> shape;
  LF_CHECK(tuple.size() >= 2 && tuple.front() == '(' && tuple.back() == ')', "{}: malformed NPY shape '{}'",
           name, tuple);
  std::string inner = tuple.substr(1, tuple.size() - 2);
  std::stringstream ss(inner);
  std::string item;
  bool last_empty = false;
  while (std::getline(ss, item, ',')) {
    LF_CHECK(!last_empty, "{}: malformed NPY shape {}", name, tuple);
    size_t b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \tL");
    if (b == std::string::npos) {
      last_empty = true;  // only "(3,)" may end on an empty item
      continue;
    }
    std::string tok = item.substr(b, e - b + 1);
    char* endp = nullptr;
    long long v = std::strtoll(tok.c_str(), &endp, 10);
    LF_CHECK(endp && *endp == '\0' && v >= 0, "{}: malformed NPY shape {}", name, tuple);
    shape.push_back(v);
  }
  return shape;
}

/// Checks magic and version in the fixed preamble (at least 10 bytes, 12 for v2/v3) and returns
/// the byte offset of the header dict; `hlen` receives the dict's length.
size_t parse_preamble(const std::string& bytes, const std::string& name, NpyHeader& h, size_t& hlen) {
  LF_CHECK(bytes.size() >= kMagicLen && std::memcmp(bytes.data(), kMagic, kMagicLen) == 0,
           "{}: not an NPY file (bad magic)", name);
  LF_CHECK(bytes.size() >= kMagicLen + 4, "{}: truncated NPY header ({} bytes)", name, bytes.size());
  h.major = static_cast<unsigned char>(bytes[6]);
  h.minor = static_cast<unsigned char>(bytes[7]);
  LF_CHECK(h.major >= 1 && h.major <= 3, "{}: unsupported NPY format version {}.{} (supported: 1.0, 2.0, 3.0)",
           name, h.major, h.minor);
  const size_t len_bytes = h.major == 1 ? 2 : 4;
  LF_CHECK(bytes.size() >= 8 + len_bytes, "{}: truncated NPY header ({} bytes)", name, bytes.size());
  hlen = 0;
  for (size_t i = 0; i < len_bytes; ++i)
    hlen |= static_cast<size_t>(static_cast<unsigned char>(bytes[8 + i])) << (8 * i);
  return 8 + len_bytes;
}

NpyHeader parse_header(const std::string& bytes, const std::string& name) {
  NpyHeader h;
  size_t hlen = 0;
  size_t pos = parse_preamble(bytes, name, h, hlen);
  LF_CHECK(bytes.size() >= pos + hlen, "{}: truncated NPY header (needs {} bytes, file has {})", name,
           pos + hlen, bytes.size());
  std::string dict = bytes.substr(pos, hlen);
  auto b = dict.find_first_not_of(" \t\n"), e = dict.find_last_not_of(" \t\n");
  dict = b == std::string::npos ? "" : dict.substr(b, e - b + 1);  // errors quote it on one line
  std::replace(dict.begin(), dict.end(), '\n', ' ');
  LF_CHECK(!dict.empty() && dict.front() == '{' && dict.back() == '}',
           "{}: malformed NPY header (expected a {{...}} dict): '{}'", name, dict);
  h.descr = dict_value(dict, "descr", name);
  std::string fo = dict_value(dict, "fortran_order", name);
  LF_CHECK(fo == "False" || fo == "True", "{}: malformed fortran_order '{}'", name, fo);
  h.fortran_order = fo == "True";
  h.shape = parse_shape(dict_value(dict, "shape", name), name);
  h.data_offset = pos + hlen;
  return h;
}

}  // namespace

torch::Tensor parse_npy(const std::string& bytes, const std::string& name) {
  NpyHeader h = parse_header(bytes, name);
  LF_CHECK(!h.fortran_order, "{}: Fortran-order arrays are not supported; save with C order "
           "(np.ascontiguousarray)", name);
  LF_CHECK(h.descr.empty() || h.descr[0] != '>', "{}: big-endian dtype '{}' is not supported; "
           "convert with arr.astype(arr.dtype.newbyteorder('<'))", name, h.descr);
  const DType* dt = find_dtype(h.descr);
  LF_CHECK(dt, "{}: unsupported NPY dtype '{}' (supported: <f4 <f8 <i4 <i8 |u1 |i1 |b1)", name, h.descr);
  int64_t n = 1;
  size_t need = dt->size;
  for (auto s : h.shape) {
    bool overflow = __builtin_mul_overflow(n, s, &n) || __builtin_mul_overflow(need, static_cast<size_t>(s), &need);
    LF_CHECK(!overflow, "{}: NPY shape {} is too large", name, detail::shape_str(h.shape));
  }
  if (n == 0) need = 0;
  size_t have = bytes.size() - h.data_offset;
  LF_CHECK(have >= need, "{}: truncated NPY data: shape {} of {} needs {} bytes, file has {}", name,
           detail::shape_str(h.shape), h.descr, need, have);
  LF_CHECK(have == need, "{}: NPY size mismatch: shape {} of {} needs {} bytes, file has {} extra",
           name, detail::shape_str(h.shape), h.descr, need, have - need);
  auto t = torch::empty(h.shape, torch::TensorOptions().dtype(dt->type));
  if (need) std::memcpy(t.data_ptr(), bytes.data() + h.data_offset, need);
  if (dt->type == torch::kBool) {
    auto* p = t.data_ptr<bool>();
    const auto* src = reinterpret_cast<const unsigned char*>(bytes.data() + h.data_offset);
    for (int64_t i = 0; i < n; ++i) {
      LF_CHECK(src[i] <= 1, "{}: bool array holds byte {} (expected 0 or 1)", name, src[i]);
      p[i] = src[i] != 0;
    }
  }
  return t;
}

NpyHeader read_npy_header(const std::string& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  LF_CHECK(f.good(), "{}: cannot open file for reading", path);
  const auto file_size = static_cast<size_t>(f.tellg());
  f.seekg(0);
  std::string head(std::min<size_t>(file_size, 12), '\0');
  f.read(&head[0], static_cast<std::streamsize>(head.size()));
  NpyHeader h;
  size_t hlen = 0;
  size_t pos = parse_preamble(head, path, h, hlen);  // validates magic/version before trusting hlen
  LF_CHECK(file_size >= pos + hlen, "{}: truncated NPY header (needs {} bytes, file has {})", path, pos + hlen,
           file_size);
  std::string bytes(pos + hlen, '\0');
  f.seekg(0);
  f.read(&bytes[0], static_cast<std::streamsize>(bytes.size()));
  LF_CHECK(static_cast<size_t>(f.gcount()) == bytes.size(), "{}: read error in NPY header", path);
  return parse_header(bytes, path);
}

torch::Tensor read_npy(const std::string& path) { return parse_npy(read_file(path), path); }

torch::Tensor read_npy(const std::string& path, std::initializer_list<int64_t> expected_shape) {
  auto t = read_npy(path);
  check_shape(t.sizes().vec(), expected_shape, path);
  return t;
}

std::string serialize_npy(const torch::Tensor& t0) {
  auto t = t0.detach().to(torch::kCPU).contiguous();
  const DType& dt = dtype_for(t.scalar_type());
  std::string shape = "(";
  for (int64_t i = 0; i < t.dim(); ++i) shape += std::to_string(t.size(i)) + (t.dim() == 1 || i + 1 < t.dim() ? "," : "") + (i + 1 < t.dim() ? " " : "");
  shape += ")";
  std::string dict = fmt::format("{{'descr': '{}', 'fortran_order': False, 'shape': {}, }}", dt.descr, shape);
  bool v2 = dict.size() + 11 > 65535;
  size_t pre = v2 ? 12 : 10;
  size_t total = pre + dict.size() + 1;
  size_t pad = (kAlign - total % kAlign) % kAlign;
  dict += std::string(pad, ' ') + "\n";
  std::string out(kMagic, kMagicLen);
  out += static_cast<char>(v2 ? 2 : 1);
  out += '\0';
  size_t hl = dict.size();
  for (size_t i = 0; i < (v2 ? 4u : 2u); ++i) out += static_cast<char>((hl >> (8 * i)) & 0xff);
  out += dict;
  size_t nbytes = static_cast<size_t>(t.numel()) * dt.size;
  if (nbytes) out.append(static_cast<const char*>(t.data_ptr()), nbytes);
  return out;
}

void write_npy(const std::string& path, const torch::Tensor& t) {
  std::string bytes;
  try {
    bytes = serialize_npy(t);
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", path, e.what()));
  }
  write_file_atomic(path, bytes);
}

}  // namespace lf::io
