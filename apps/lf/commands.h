// apps/lf/commands.h — the lf subcommands. Each returns an exit code (apps/lf/cli.h).
#pragma once

namespace lf::cli {

int cmd_generate(int argc, char** argv);
int cmd_verify_reference(int argc, char** argv);
int cmd_info(int argc, char** argv);
int cmd_render(int argc, char** argv);
int cmd_export(int argc, char** argv);
int cmd_ablate(int argc, char** argv);
int cmd_eval(int argc, char** argv);
int cmd_train(int argc, char** argv);
int cmd_dataset(int argc, char** argv);
int cmd_heldout(int argc, char** argv);

}  // namespace lf::cli
