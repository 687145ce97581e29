// The program's version and the git commit it was built from, for
// `atlas --version`, the manifest of every result and the PNG provenance:
// a result says exactly which code produced it.
//
//   std::printf("%s\n", atlas::cli::VersionString().c_str());
//   // "0.1.0 (git 1a2b3c4d5e6f)", or "0.1.0 (git unknown)" from a tarball
//
// The commit is read at build time (cmake/GitVersion.cmake), not at
// configure time, so a rebuild after a new commit reports the new commit.
#ifndef ATLAS_ATLAS_VERSION_H_
#define ATLAS_ATLAS_VERSION_H_

#include <string>
#include <string_view>

namespace atlas::cli {

// The release version of CMakeLists.txt's project(), e.g. "0.1.0".
std::string_view ReleaseVersion();

// The abbreviated commit hash, "-dirty" appended when tracked files differed
// from it; "unknown" outside a git checkout (or ATLAS_GIT_COMMIT from the
// environment of the build, for packagers).
std::string_view GitCommit();

// "0.1.0 (git 1a2b3c4d5e6f)".
std::string VersionString();

// "atlas 0.1.0 (git 1a2b3c4d5e6f)": the Software of PNG provenance.
std::string SoftwareName();

}  // namespace atlas::cli

#endif  // ATLAS_ATLAS_VERSION_H_
