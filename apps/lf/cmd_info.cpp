// lf info — what a model config / converted checkpoint holds.
#include <cstdio>

#include "apps/lf/cli.h"
#include "apps/lf/commands.h"
#include "lf/core/error.h"
#include "lf/core/shapes.h"
#include "lf/io/checkpoint.h"
#include "lf/io/yaml_config.h"
#include "lf/model/config.h"
#include "lf/model/intergen.h"

namespace lf::cli {
namespace {

int64_t count(const io::TensorMap& m, const std::string& prefix) {
  int64_t n = 0;
  for (const auto& kv : m)
    if (kv.first.rfind(prefix, 0) == 0) n += kv.second.numel();
  return n;
}

}  // namespace

int cmd_info(int argc, char** argv) {
  auto flags = common_flags(true);
  flags.insert(flags.begin(), {{"checkpoint", "converted checkpoint to summarise and check against the config"}});
  Args a = parse(argc, argv, 2, "info", flags);
  model::ModelConfig cfg;
  if (a.help) {
    std::printf("%s", help_text("info", "[--config configs/model/intergen.yaml] [--checkpoint F]",
                                "Prints the model sizes and parameter counts; with --checkpoint also its tensor count, "
                                "metadata and whether it loads into the configured model (missing/unexpected lists).",
                                flags, &cfg).c_str());
    return kExitOk;
  }
  if (!a.config.empty()) io::load_config(a.config, cfg);
  io::apply_overrides(cfg, a.sets);
  validate_all(cfg);
  std::printf("%s\n", version_string().c_str());
  model::InterGen net(cfg);
  auto state = io::module_state(*net);
  std::printf("model: %lld denoiser blocks, latent %lld, %lld heads, ff %lld; CLIP text %lld wide, %lld layers, "
              "%lld heads; text encoder %lld layers\n",
              (long long)cfg.num_layers, (long long)cfg.latent_dim, (long long)cfg.num_heads, (long long)cfg.ff_size,
              (long long)cfg.clip_width, (long long)cfg.clip_layers, (long long)cfg.clip_heads,
              (long long)cfg.text_enc_layers);
  std::printf("state tensors: %zu\nparameters: denoiser %lld, clipTransEncoder %lld, CLIP tower %lld\n", state.size(),
              (long long)count(state, "decoder.net.") - (long long)count(state, "decoder.net.sequence_pos_encoder") -
                  (long long)count(state, "decoder.net.embed_timestep.sequence_pos_encoder"),
              (long long)count(state, "clipTransEncoder."),
              (long long)(count(state, "clip_transformer.") + count(state, "token_embedding.") +
                          count(state, "ln_final.") + count(state, "positional_embedding")));
  if (a.has("checkpoint")) {
    std::string path = a.get("checkpoint");
    auto sd = io::load_tensor_archive(path);
    std::printf("checkpoint %s: %zu tensors, %lld values\n", path.c_str(), sd.size(), (long long)count(sd, ""));
    std::string meta = io::load_tensor_archive_meta(path);
    if (!meta.empty()) std::printf("meta: %s\n", meta.c_str());
    auto rep = io::load_state_dict(*net, sd, /*strict=*/false);
    if (rep.ok()) {
      std::printf("loads into the configured model: yes (%lld tensors)\n", (long long)rep.loaded);
    } else {
      std::printf("loads into the configured model: NO\n%s\n", rep.describe().c_str());
      return kExitFailed;
    }
  }
  return kExitOk;
}

}  // namespace lf::cli
