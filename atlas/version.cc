#include "atlas/version.h"

namespace atlas::cli {

std::string_view ReleaseVersion() { return ATLAS_VERSION; }

std::string VersionString() {
  return std::string(ReleaseVersion()) + " (git " + std::string(GitCommit()) + ")";
}

std::string SoftwareName() { return "atlas " + VersionString(); }

}  // namespace atlas::cli
