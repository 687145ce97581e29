#include "figures/provenance.h"

#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "files/owned_files.h"
#include "sweep/results/manifest_keys.h"
#include "sweep/results/result.h"
#include "sweep/results/run_directory.h"

namespace atlas {

std::string ConfigDigestOf(const std::filesystem::path& result_dir) {
  std::string text, error;
  if (!ReadRegularFile((result_dir / kManifestFileName).string(), kMaxManifestBytes, &text,
                       &error)) {
    return "unknown (" + error + ")";
  }
  try {
    const nlohmann::json manifest = nlohmann::json::parse(text);
    const auto hash = manifest.find(manifest_key::kConfigHash);
    if (hash != manifest.end() && hash->is_string()) return hash->get<std::string>();
  } catch (const nlohmann::json::exception&) {
    return "unknown (manifest.json is not JSON)";
  }
  return "unknown (manifest.json has no config_hash)";
}

std::string CommandLine() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!raw.empty() && raw.back() == '\0') raw.pop_back();
  for (char& c : raw) {
    if (c == '\0') c = ' ';
  }
  return raw.empty() ? "atlas" : raw;
}

std::vector<PngText> ProvenanceText(const std::string& software, const std::string& config_digest) {
  return {
      {"Software", software}, {"Config digest", config_digest}, {"Command line", CommandLine()}};
}

}  // namespace atlas
