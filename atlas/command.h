// The command line is thin: each subcommand lives in its own file, parses and
// validates its options, calls the libraries and prints. A subcommand
// registers itself with CLI11 and returns the callback that runs it.
#ifndef ATLAS_ATLAS_COMMAND_H_
#define ATLAS_ATLAS_COMMAND_H_

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/model.h"

#ifndef ATLAS_WITH_RENDER
#define ATLAS_WITH_RENDER 0  // built with -DATLAS_RENDER=OFF: no figures
#endif

namespace atlas {
struct AtlasRenderSummary;  // figures/atlas_figure.h
}  // namespace atlas

namespace atlas::cli {

// Thrown for bad input; main prints "atlas: error: <what>" and exits 1.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using Runner = std::function<int()>;

Runner AddOrbitCommand(CLI::App& app);
Runner AddBalanceCommand(CLI::App& app);
Runner AddRunCommand(CLI::App& app);
Runner AddPlanCommand(CLI::App& app);
Runner AddMergeCommand(CLI::App& app);
Runner AddRenderCommand(CLI::App& app);
Runner AddFiguresCommand(CLI::App& app);
Runner AddControlCommand(CLI::App& app);
Runner AddSchemaCommand(CLI::App& app);
Runner AddSectionCommand(CLI::App& app);
Runner AddProfileCommand(CLI::App& app);

// Draws atlas.png and the per-panel PNGs of a finished result (run, merge),
// with the provenance text chunks. A failure is a warning, not an error:
// atlas.csv and manifest.json are already safe on disk, and `atlas render
// DIR` can try again.
void RenderFinishedResult(const std::string& dir);

#if ATLAS_WITH_RENDER
// One warning line on stderr for each file of the previous render that a
// render left in place (changed since it was written, …): the user's now.
void WarnKeptFigures(const AtlasRenderSummary& summary);
#endif

// The command line as main received it, for messages that tell the user what
// to type next (the resume hint of an interrupted run).
void SetInvocation(int argc, char** argv);
const std::vector<std::string>& Invocation();

// `text` on one line: control characters (a newline in a file name or in a
// parser's quote of binary input) shown as \xNN, so that an error is always
// exactly one line.
std::string OneLine(std::string_view text);

// `text` as one word for a POSIX shell: unchanged when it is made only of
// characters no shell treats specially, else in single quotes.
std::string ShellQuote(const std::string& text);
// A --plot FILE must name a figure format by its extension (.png, .pdf,
// .svg) and the binary must draw at all; else a UsageError, before any work.
void CheckPlotPath(const std::string& path);

#if !ATLAS_WITH_RENDER
// The stand-in for a drawing subcommand in a build without rendering: it
// takes any arguments and refuses with one line saying so.
Runner AddCommandBuiltWithoutRendering(CLI::App& app, const std::string& name,
                                       const std::string& description);
#endif

// "1,2,3" → (1, 2, 3); anything but three finite comma-separated numbers is a
// UsageError naming the option.
Vec3 ParseVec3(const std::string& text, const std::string& option);

// `count` finite comma-separated numbers, else a UsageError naming the
// option and the expected `form` (e.g. "n1,...,n6").
std::vector<double> ParseNumbers(const std::string& text, const std::string& option, int count,
                                 const std::string& form);

// A finite number, else a UsageError naming the option.
double RequireFinite(double value, const std::string& option);

// For a --seed: decimal digits of 0 to 2⁶⁴ − 1. CLI11 alone reads "-1" and
// an overflow as 2⁶⁴ − 1 and "010" as octal 8; this refuses the first two
// and reads the last as ten.
inline CLI::Validator SeedValidator() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const bool digits =
            !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        errno = 0;
        if (digits) std::strtoull(text.c_str(), nullptr, 10);
        if (!digits || errno == ERANGE) {
          return "must be an integer from 0 to 18446744073709551615, got '" + text + "'";
        }
        text.erase(0, std::min(text.find_first_not_of('0'), text.size() - 1));
        return "";
      },
      "0..2^64-1");
}

}  // namespace atlas::cli

#endif  // ATLAS_ATLAS_COMMAND_H_
