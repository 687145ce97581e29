// atlas: the geometric atlas of heavy rigid-body dynamics on SU(2).
#include <glog/logging.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <sstream>
#include <vector>

#include "atlas/command.h"
#include "atlas/standard_streams.h"
#include "atlas/version.h"
#include "core/integrator.h"
#include "sweep/engine/stop_signal.h"
#if ATLAS_WITH_RENDER
#include "draw/figure_file.h"
#include "draw/render_error.h"
#endif

namespace atlas::cli {
namespace {

std::vector<std::string>& InvocationStorage() {
  static std::vector<std::string> words;
  return words;
}

}  // namespace

void SetInvocation(int argc, char** argv) { InvocationStorage().assign(argv, argv + argc); }

const std::vector<std::string>& Invocation() { return InvocationStorage(); }

std::string ShellQuote(const std::string& text) {
  const bool plain = !text.empty() && text.find_first_not_of(
                                          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                          "0123456789_-+=./,:@%") == std::string::npos;
  if (plain) return text;
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string OneLine(std::string_view text) {
  std::string line;
  for (char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", byte);
      line += escaped;
    } else {
      line += c;
    }
  }
  return line;
}

std::vector<double> ParseNumbers(const std::string& text, const std::string& option, int count,
                                 const std::string& form) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    // strtod, not stod: stod throws the same out_of_range for an overflow
    // and for a subnormal result, and neither is "not a number".
    const char* begin = item.c_str();
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(begin, &end);
    if (end == nullptr || end == begin || *end != '\0') {
      throw UsageError(option + ": '" + item + "' is not a number (expected " + form + ")");
    }
    if (errno == ERANGE && std::fabs(value) > 1) {
      throw UsageError(option + ": '" + item + "' is out of range (beyond +-1.8e308)");
    }
    if (errno == ERANGE || std::fpclassify(value) == FP_SUBNORMAL) {
      throw UsageError(option + ": '" + item +
                       "' is subnormal (nonzero but below 2.2e-308 in magnitude)");
    }
    values.push_back(RequireFinite(value, option));
  }
  if (static_cast<int>(values.size()) != count || (!text.empty() && text.back() == ',')) {
    throw UsageError(option + ": expected " + std::to_string(count) + " comma-separated numbers " +
                     form + ", got '" + text + "'");
  }
  return values;
}

Vec3 ParseVec3(const std::string& text, const std::string& option) {
  const std::vector<double> values = ParseNumbers(text, option, 3, "x,y,z");
  return Vec3(values[0], values[1], values[2]);
}

void CheckPlotPath(const std::string& path) {
#if ATLAS_WITH_RENDER
  try {
    FigureFormatOf(path);
  } catch (const RenderError& e) {
    throw UsageError(std::string("--plot: ") + e.what());
  }
#else
  throw UsageError("--plot " + path +
                   ": this atlas was built without rendering (ATLAS_RENDER=OFF)");
#endif
}

#if !ATLAS_WITH_RENDER
Runner AddCommandBuiltWithoutRendering(CLI::App& app, const std::string& name,
                                       const std::string& description) {
  CLI::App* sub = app.add_subcommand(name, description + " (not built: ATLAS_RENDER=OFF)");
  // Every argument is the stand-in's own: falling through to the parent,
  // DIR would be refused as "not expected" instead of saying why.
  sub->fallthrough(false);
  sub->allow_extras();
  return [name]() -> int {
    throw UsageError(name + ": this atlas was built without rendering (ATLAS_RENDER=OFF)");
  };
}
#endif

double RequireFinite(double value, const std::string& option) {
  std::string error;
  if (!CheckFinite(value, option, &error)) throw UsageError(error);
  return value;
}

namespace {

void PrintIntegratorTable() {
  std::printf("%-14s %-6s %-9s %-8s %s\n", "name", "order", "stepping", "batched", "description");
  for (const IntegratorInfo& info : IntegratorTable()) {
    std::printf("%-14.*s %-6d %-9s %-8s %.*s\n", static_cast<int>(info.name.size()),
                info.name.data(), info.order, info.adaptive ? "adaptive" : "fixed",
                info.batch_plan != nullptr ? "yes" : "no",
                static_cast<int>(info.description.size()), info.description.data());
  }
}

// Ceres logs through glog: uninitialised, glog prints its warnings and the
// solver's "Terminating: …" lines to stderr, into batch logs, past --quiet;
// initialised with its defaults it would write log files to /tmp. Here it
// logs to stderr only, and only fatal errors unless --verbose.
void InitSolverLogging(const char* argv0, bool verbose) {
  FLAGS_logtostderr = true;
  FLAGS_minloglevel = verbose ? google::GLOG_INFO : google::GLOG_FATAL;
  if (!google::IsGoogleLoggingInitialized()) google::InitGoogleLogging(argv0);
}

int Main(int argc, char** argv) {
  SetInvocation(argc, argv);
  InitSolverLogging(argv[0], false);
  CLI::App app{"Curvature Atlas: heavy rigid-body dynamics on SU(2) over the inertia plane"};
  app.require_subcommand(0, 1);
  app.fallthrough();  // --verbose after the subcommand too
  bool list_integrators = false, verbose = false;
  app.add_flag("--list-integrators", list_integrators, "Print the integrator table and exit");
  app.add_flag("--verbose", verbose, "Also print the solvers' own log (Ceres, via glog)");
  app.set_version_flag("--version", "atlas " + VersionString());

  std::vector<std::pair<CLI::App*, Runner>> commands;
  auto add = [&](Runner (*adder)(CLI::App&)) {
    std::size_t before = app.get_subcommands({}).size();
    Runner runner = adder(app);
    commands.emplace_back(app.get_subcommands({})[before], std::move(runner));
  };
  add(AddOrbitCommand);
  add(AddBalanceCommand);
  add(AddRunCommand);
  add(AddPlanCommand);
  add(AddMergeCommand);
  add(AddRenderCommand);
  add(AddFiguresCommand);
  add(AddControlCommand);
  add(AddSchemaCommand);
  add(AddSectionCommand);
  add(AddProfileCommand);
  // `atlas help [COMMAND]`, as --help and COMMAND --help print.
  CLI::App* help = app.add_subcommand("help", "Print this help; help COMMAND: that command's");
  std::string help_topic;
  help->add_option("COMMAND", help_topic, "A command, e.g. run");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "atlas: error: %s\n", OneLine(e.what()).c_str());
    return 2;
  }
  if (verbose) InitSolverLogging(argv[0], true);
  if (list_integrators) {
    PrintIntegratorTable();
    return 0;
  }
  for (auto& [subcommand, runner] : commands) {
    // Only `run` catches the stop signals (it installs the handlers that
    // take the held ones); every other command gets them as it started.
    if (subcommand->parsed() && subcommand->get_name() != "run") ReleaseStopSignals();
    if (subcommand->parsed()) return runner();
  }
  if (help->parsed()) {
    // App::help() would print the help of the subcommand parsed, `help`;
    // this is the text --help prints (of the program, or of the command).
    if (help_topic.empty()) {
      std::fputs(
          app.get_formatter()->make_help(&app, app.get_name(), CLI::AppFormatMode::Normal).c_str(),
          stdout);
      return 0;
    }
    for (auto& [subcommand, runner] : commands) {
      if (subcommand->get_name() == help_topic) {
        std::fputs(subcommand->help(app.get_name()).c_str(), stdout);
        return 0;
      }
    }
    throw UsageError("help: no command '" + help_topic + "' (atlas help lists them)");
  }
  std::fputs(app.help().c_str(), stdout);
  return 0;
}

}  // namespace
}  // namespace atlas::cli

int main(int argc, char** argv) {
  // From the first instant a stop signal waits for `run`'s handlers, which
  // exit 75 with the resume hint, instead of killing it by its default
  // action (143) during the loading of its options and of MPI.
  atlas::HoldStopSignals();
  atlas::cli::ReserveStandardStreams();
  try {
    return atlas::cli::CloseStdout(atlas::cli::Main(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "atlas: error: %s\n", atlas::cli::OneLine(e.what()).c_str());
    // Out without the exit handlers: the unwinding has removed every
    // temporary and every result is committed atomically, so they have
    // nothing left to do, and HDF5's (Debian 12's 1.10) crashes on a file
    // whose close failed, as a netCDF-4 file's does on a full disk.
    std::fflush(nullptr);
    std::_Exit(1);
  }
}
