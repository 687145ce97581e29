// `atlas schema [--markdown]`: the columns of a result, from the result
// schema itself (docs/output-columns.md is the --markdown output).
#include <cstdio>
#include <string>

#include "atlas/command.h"
#include "sweep/config/result_schema.h"

namespace atlas::cli {

Runner AddSchemaCommand(CLI::App& app) {
  CLI::App* sub =
      app.add_subcommand("schema", "List the columns of atlas.csv and atlas.nc with their units");
  auto markdown = std::make_shared<bool>(false);
  sub->add_flag("--markdown", *markdown,
                "Print the reference page (docs/output-columns.md) with every definition");
  return [markdown]() -> int {
    if (*markdown) {
      std::fputs(SchemaMarkdown().c_str(), stdout);
      return 0;
    }
    std::printf("%-26s %-9s %-7s %-6s %s\n", "name", "type", "extent", "units", "long name");
    for (const ColumnDescriptor& c : kResultColumns) {
      // An opt-in layer's columns are in a result only when it is computed.
      // Appended piecewise: GCC 12's false -Wrestrict on a literal + std::string.
      std::string only;
      if (IsOptIn(c.layer)) {
        only = " [only when layers.";
        only += LayerName(c.layer);
        only += " = true]";
      }
      std::printf("%-26.*s %-9.*s %-7.*s %-6.*s %.*s%s%s\n", static_cast<int>(c.name.size()),
                  c.name.data(), static_cast<int>(ValueTypeName(c.type).size()),
                  ValueTypeName(c.type).data(), static_cast<int>(ExtentName(c.extent).size()),
                  ExtentName(c.extent).data(), static_cast<int>(c.units.size()), c.units.data(),
                  static_cast<int>(c.long_name.size()), c.long_name.data(),
                  c.components > 1 ? " (3 components)" : "", only.c_str());
    }
    return 0;
  };
}

}  // namespace atlas::cli
