// lf train — trains or fine-tunes InterGen with its own objective (lf/train/trainer.h); shows a
// progress bar with loss and throughput and draws the loss curve (loss_curve.png) at the end.
#include <cstdio>
#include <memory>
#include <optional>
#include <set>

#include "apps/lf/cli.h"
#include "apps/lf/commands.h"
#include "lf/core/error.h"
#include "lf/core/interrupt.h"
#include "lf/core/progress.h"
#include "lf/core/strings.h"
#include "lf/core/threads.h"
#include "lf/data/interhuman.h"
#include "lf/dist/group.h"
#include "lf/experiment/pipeline.h"
#include "lf/io/yaml_config.h"
#include "lf/motion/preprocess.h"
#include "lf/render/plot.h"
#include "lf/text/tokenizer.h"
#include "lf/text/word_tokenizer.h"
#include "lf/train/trainer.h"

namespace lf::cli {
namespace {

void draw_loss_curve(const std::string& png, const train::TrainResult& r) {
  render::Series train_s{"train total", {}, {}}, val_s{"validation total", {}, {}};
  for (size_t i = 0; i < r.losses.size(); ++i) {
    train_s.x.push_back(static_cast<double>(r.first_step + static_cast<int64_t>(i) + 1));
    train_s.y.push_back(r.losses[i]);
  }
  for (const auto& [step, v] : r.val_losses) {
    val_s.x.push_back(static_cast<double>(step));
    val_s.y.push_back(v);
  }
  std::vector<render::Series> series{train_s};
  if (!val_s.x.empty()) series.push_back(val_s);
  render::PlotOptions o;
  o.title = "lf train: InterGen loss";
  o.x_label = "step";
  o.y_label = "loss (total)";
  o.log_y = true;
  render::line_plot(png, series, o);
}

}  // namespace

int cmd_train(int argc, char** argv) {
  auto flags = common_flags(true);
  flags.insert(flags.begin(), {{"resume", "continue from a ckpt_<step>.pt (= --set resume=...)"},
                               {"init", "fine-tune from a converted checkpoint (= --set init_checkpoint=...)"},
                               {"out", "output folder (= --set out_dir=...)"},
                               {"steps", "total steps (= --set steps=N)"}});
  Args a = parse(argc, argv, 2, "train", flags);
  train::TrainConfig cfg;
  if (a.help) {
    std::printf("%s", help_text("train", "--config configs/train/X.yaml [--set k=v] [--steps N] [--out DIR] [--resume F | --init F]",
                                "Trains (or fine-tunes) the InterGen network with InterGen's losses. Writes checkpoints "
                                "(lf tensor archives, loadable by lf generate), global_mean/std.npy, train_log.csv, "
                                "config.yaml and loss_curve.png into the output folder.",
                                flags, &cfg).c_str());
    return kExitOk;
  }
  LF_CHECK(a.positional.empty(), "lf train: unexpected argument '{}'", a.positional.empty() ? "" : a.positional[0]);
  if (!a.config.empty()) io::load_config(a.config, cfg);
  std::vector<std::string> sets = a.sets;
  if (a.has("resume")) sets.push_back("resume=" + a.get("resume"));
  if (a.has("init")) sets.push_back("init_checkpoint=" + a.get("init"));
  if (a.has("out")) sets.push_back("out_dir=" + a.get("out"));
  if (a.has("steps")) sets.push_back("steps=" + a.get("steps"));
  io::apply_overrides(cfg, sets);

  const int64_t context = cfg.model.clip_context_length;
  train::TokenizeFn tokenize;
  std::shared_ptr<text::WordTokenizer> words;
  if (cfg.tokenizer == "words") {
    // The vocabulary of every caption and of its left/right-mirrored form (the mirror augmentation).
    // (source bvh: data.captions; source interhuman: the training split's annots, mirrored
    // entries included).
    std::vector<std::string> caps;
    if (cfg.source == "interhuman") {
      const data::InterHumanDataset ds(cfg.interhuman.dataset);
      for (const auto& e : ds.entries()) caps.insert(caps.end(), e.texts.begin(), e.texts.end());
    }
    for (const auto& c : cfg.data.captions) {
      caps.push_back(c);
      caps.push_back(motion::swap_left_right_text(c));
    }
    // A fine-tune or a resumed run keeps the vocabulary its archive embeds: the token table's ids
    // keep the meaning they were trained with.
    const std::string& from = !cfg.resume.empty() ? cfg.resume : cfg.init_checkpoint;
    auto inherited = from.empty() ? std::nullopt : experiment::archive_word_vocab(from);
    if (inherited) {
      LF_CHECK(inherited->vocab_size() == cfg.model.clip_vocab_size,
               "{}: embedded vocabulary has {} ids but model.clip_vocab_size is {}", from, inherited->vocab_size(),
               cfg.model.clip_vocab_size);
      std::set<std::string> unknown;
      for (const auto& c : caps)
        for (auto& w : inherited->unknown_words(c)) unknown.insert(w);
      if (!unknown.empty() && !a.quiet)
        std::fprintf(stderr, "lf train: warning: %zu caption words are not in %s's vocabulary and train as the "
                     "unknown token: %s\n", unknown.size(), from.c_str(), join({unknown.begin(), unknown.end()}).c_str());
      words = std::make_shared<text::WordTokenizer>(std::move(*inherited));
    } else {
      try {
        words = std::make_shared<text::WordTokenizer>(text::WordTokenizer::build(caps, cfg.model.clip_vocab_size));
      } catch (const Error& e) {
        throw Error(fmt::format("tokenizer: words: {}", e.what()));
      }
    }
    tokenize = [words, context](const std::vector<std::string>& t) { return words->tokenize(t, context, true); };
  } else {
    auto tok = std::make_shared<text::ClipTokenizer>(text::ClipTokenizer::from_file(cfg.vocab));
    tokenize = [tok, context](const std::vector<std::string>& t) { return tok->tokenize(t, context, true); };
  }
  auto group = join_job("train", cfg.device, a);  // data parallel when launched with several processes
  // fp32 products (autocast is CUDA-only): OpenBLAS's pool gets the cores (lf/core/threads.h).
  set_cpu_threads(0, ProductPool::kBlas);
  train::Trainer trainer(cfg, tokenize, group);
  if (words) trainer.set_checkpoint_meta(train::kMetaTextVocab, experiment::word_vocab_json(*words, context));
  if (group->is_main()) io::save_config(cfg.out_dir + "/config.yaml", cfg);

  Progress bar(cfg.steps - trainer.step(), "train", a.quiet ? Progress::Mode::kSilent : Progress::Mode::kAuto);
  const int64_t first = trainer.step();
  double last_val = -1;
  auto result = trainer.run([&](const train::TrainStats& s) {
    if (s.validated) last_val = s.val_total;
    std::string suffix = fmt::format("loss {:.4g} lr {:.2g} {:.1f} samples/s", s.total, s.lr, s.samples_per_s);
    if (last_val >= 0) suffix += fmt::format(" val {:.4g}", last_val);
    bar.update(s.step - first, suffix);
    return true;
  });
  bar.finish(fmt::format("loss {:.4g}", result.losses.empty() ? 0.0 : result.losses.back()));
  if (result.interrupted) {
    std::fprintf(stderr, "lf train: interrupted at step %lld of %lld; kept %s; resume with --set resume=%s\n",
                 static_cast<long long>(result.last_step), static_cast<long long>(cfg.steps),
                 result.final_checkpoint.c_str(), result.final_checkpoint.c_str());
    return lf::kExitInterrupted;
  }
  if (result.stopped_by_time_limit)
    std::fprintf(stderr, "lf train: warning: time_limit_s = %g reached at step %lld of %lld; the learning rate had not "
                 "finished its schedule\n", cfg.time_limit_s, static_cast<long long>(result.last_step),
                 static_cast<long long>(cfg.steps));
  std::string png = cfg.out_dir + "/loss_curve.png";
  if (group->is_main() && render::render_available() && !result.losses.empty()) draw_loss_curve(png, result);
  if (!a.quiet)
    std::fprintf(stderr, "lf train: steps %lld -> %lld in %.1f s -> %s%s\n", static_cast<long long>(result.first_step),
                 static_cast<long long>(result.last_step), result.seconds, result.final_checkpoint.c_str(),
                 render::render_available() ? (" (curve: " + png + ")").c_str() : "");
  return kExitOk;
}

}  // namespace lf::cli
