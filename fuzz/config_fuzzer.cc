// libFuzzer harness of the config reader: any bytes as a config file (and,
// after a first NUL, as --set overrides, one per line). The reader must
// refuse with a reason or accept, without crashing, leaking or undefined
// behaviour, and what it accepts must be a config whose canonical text reads back to the
// same config (the identity of a run's results hangs on that).
//
//   build-sanitize/bin/config_fuzzer -max_total_time=60 fuzz/corpus/config
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "sweep/config/config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  const std::string_view text = input.substr(0, nul);
  std::vector<std::string> overrides;
  if (nul != std::string_view::npos) {
    std::string_view rest = input.substr(nul + 1);
    while (!rest.empty()) {
      const std::size_t end = rest.find('\n');
      overrides.emplace_back(rest.substr(0, end));
      rest = end == std::string_view::npos ? std::string_view() : rest.substr(end + 1);
    }
  }
  atlas::SweepConfig config;
  std::string error;
  if (!atlas::LoadSweepConfig(text, "fuzz.toml", overrides, &config, &error)) {
    // Refused: with a reason that names where, the file (with its line) or
    // the --set. The reason may quote the input's own bytes, newlines too;
    // the command line prints it as one line (control bytes escaped).
    if (error.rfind("fuzz.toml", 0) != 0 && error.rfind("--set ", 0) != 0) __builtin_trap();
    return 0;
  }
  const std::string canonical = atlas::CanonicalToml(config);
  atlas::SweepConfig again;
  if (!atlas::LoadSweepConfig(canonical, "canonical", {}, &again, &error)) __builtin_trap();
  if (atlas::CanonicalToml(again) != canonical) __builtin_trap();
  return 0;
}
