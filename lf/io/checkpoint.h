// lf/io/checkpoint.h — lf's tensor archive (a TorchScript module with attributes
// `tensors: Dict[str, Tensor]` and `meta: str`, written by scripts/convert_intergen.py or by
// save_tensor_archive) and loading such a name -> tensor map onto a torch::nn::Module BY NAME
// (module.named_parameters() / named_buffers(); no translation table).
#pragma once

#include <torch/torch.h>

#include <string>
#include <utility>
#include <vector>

#include "lf/io/json.h"

namespace lf::io {

/// Ordered name -> tensor list (archive / checkpoint order).
using TensorMap = std::vector<std::pair<std::string, torch::Tensor>>;

/// Reads the `tensors` attribute of a tensor archive (CPU tensors, archive order).
/// Throws lf::Error naming the file if it is missing, not a TorchScript archive, or has no
/// `tensors` Dict[str, Tensor] attribute.
TensorMap load_tensor_archive(const std::string& path);

/// Reads the `meta` string attribute of a tensor archive ("" if absent).
std::string load_tensor_archive_meta(const std::string& path);

/// The `meta` attribute parsed as JSON, as lf writes it; null for an archive whose meta is absent
/// or is not JSON (another tool's, a converted InterGen checkpoint). Meta that starts like JSON and
/// does not parse is an lf::Error naming the file (a damaged archive, not one without metadata:
/// reading it as "nothing embedded" would silently take other files instead).
Json load_tensor_archive_json(const std::string& path);

/// Writes `tensors` (moved to CPU) and `meta_json` as a tensor archive, atomically
/// (temp file + rename). Duplicate names are an lf::Error.
void save_tensor_archive(const std::string& path, const TensorMap& tensors, const std::string& meta_json);

/// Every tensor of a module's state (parameters then buffers), by dotted name.
TensorMap module_state(const torch::nn::Module& m);

struct LoadReport {
  std::vector<std::string> missing;     ///< module names with no tensor in the map
  std::vector<std::string> unexpected;  ///< map names the module does not have
  std::vector<std::string> mismatched;  ///< "name: archive (a, b) vs module (c, d)" (dtype too)
  int64_t loaded = 0;                   ///< tensors copied into the module
  bool ok() const { return missing.empty() && unexpected.empty() && mismatched.empty(); }
  /// Multi-line description listing every problem (empty when ok()).
  std::string describe() const;
};

/// Copies every tensor of `sd` whose name and shape match into `m` (no grad, device/dtype of
/// the module's tensor kept). strict: any missing / unexpected / mismatched entry throws an
/// lf::Error listing all of them (the module is left unchanged in that case). Non-strict: the
/// matching tensors are loaded and the report lists the rest.
LoadReport load_state_dict(torch::nn::Module& m, const TensorMap& sd, bool strict);

}  // namespace lf::io
