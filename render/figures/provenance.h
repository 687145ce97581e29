// Provenance written into every PNG: the software version, the digest of the
// config that produced the data, and the command line that drew it (PNG text
// chunks "Software", "Config digest", "Command line").
//
//   std::vector<atlas::PngText> text =
//       atlas::ProvenanceText("atlas 0.1.0", atlas::ConfigDigestOf("out/atlas"));
#ifndef ATLAS_FIGURES_PROVENANCE_H_
#define ATLAS_FIGURES_PROVENANCE_H_

#include <filesystem>
#include <string>
#include <vector>

#include "draw/png_io.h"

namespace atlas {

// The "config_hash" the sweep wrote into DIR/manifest.json, or a note saying
// why there is none.
std::string ConfigDigestOf(const std::filesystem::path& result_dir);

// This process's command line, arguments joined by spaces (from
// /proc/self/cmdline; "atlas" where that is unreadable).
std::string CommandLine();

std::vector<PngText> ProvenanceText(const std::string& software, const std::string& config_digest);

}  // namespace atlas

#endif  // ATLAS_FIGURES_PROVENANCE_H_
