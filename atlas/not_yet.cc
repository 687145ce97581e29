// Subcommands whose issue has not landed yet: they say so instead of
// pretending. Each moves to its own file when it is built.
#include "atlas/command.h"

namespace atlas::cli {
namespace {

[[maybe_unused]] Runner NotYet(CLI::App& app, const char* name, const char* what) {
  CLI::App* sub = app.add_subcommand(name, what);
  sub->allow_extras();
  std::string message = std::string(name) + ": not built yet";
  return [message]() -> int { throw UsageError(message); };
}

}  // namespace

}  // namespace atlas::cli
