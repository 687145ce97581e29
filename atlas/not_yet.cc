// Subcommands whose issue has not landed yet: they say so instead of
// pretending. Each moves to its own file when it is built.
#include "atlas/command.h"

namespace atlas::cli {
namespace {

Runner NotYet(CLI::App& app, const char* name, const char* what) {
  CLI::App* sub = app.add_subcommand(name, what);
  sub->allow_extras();
  std::string message = std::string(name) + ": not built yet";
  return [message]() -> int { throw UsageError(message); };
}

}  // namespace

Runner AddRenderCommand(CLI::App& app) {
  return NotYet(app, "render", "Draw the figures of a finished result");
}
Runner AddFiguresCommand(CLI::App& app) {
  return NotYet(app, "figures", "Regenerate the paper's Figure 1 and Table A7");
}

}  // namespace atlas::cli
