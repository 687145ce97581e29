// atlas: the geometric atlas of heavy rigid-body dynamics on SU(2).
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <sstream>
#include <vector>

#include "atlas/command.h"
#include "core/integrator.h"

namespace atlas::cli {

std::vector<double> ParseNumbers(const std::string& text, const std::string& option, int count,
                                 const std::string& form) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    std::size_t used = 0;
    double value = 0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size()) {
      throw UsageError(option + ": '" + item + "' is not a number (expected " + form + ")");
    }
    values.push_back(RequireFinite(value, option));
  }
  if (static_cast<int>(values.size()) != count || (!text.empty() && text.back() == ',')) {
    throw UsageError(option + ": expected " + std::to_string(count) +
                     " comma-separated numbers " + form + ", got '" + text + "'");
  }
  return values;
}

Vec3 ParseVec3(const std::string& text, const std::string& option) {
  const std::vector<double> values = ParseNumbers(text, option, 3, "x,y,z");
  return Vec3(values[0], values[1], values[2]);
}

double RequireFinite(double value, const std::string& option) {
  if (!std::isfinite(value)) throw UsageError(option + ": must be finite");
  return value;
}

namespace {

void PrintIntegratorTable() {
  std::printf("%-14s %-6s %-9s %s\n", "name", "order", "stepping", "description");
  for (const IntegratorInfo& info : IntegratorTable()) {
    std::printf("%-14.*s %-6d %-9s %.*s\n", static_cast<int>(info.name.size()), info.name.data(),
                info.order, info.adaptive ? "adaptive" : "fixed",
                static_cast<int>(info.description.size()), info.description.data());
  }
}

int Main(int argc, char** argv) {
  CLI::App app{"Curvature Atlas: heavy rigid-body dynamics on SU(2) over the inertia plane"};
  app.require_subcommand(0, 1);
  bool list_integrators = false;
  app.add_flag("--list-integrators", list_integrators, "Print the integrator table and exit");
  app.set_version_flag("--version", "atlas " ATLAS_VERSION);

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

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "atlas: error: %s\n", e.what());
    return 2;
  }
  if (list_integrators) {
    PrintIntegratorTable();
    return 0;
  }
  for (auto& [subcommand, runner] : commands) {
    if (subcommand->parsed()) return runner();
  }
  std::fputs(app.help().c_str(), stdout);
  return 0;
}

}  // namespace
}  // namespace atlas::cli

int main(int argc, char** argv) {
  try {
    return atlas::cli::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "atlas: error: %s\n", e.what());
    return 1;
  }
}
