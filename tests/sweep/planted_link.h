// Plants a symbolic link at the name this process's next temporary for
// `target` will have, as an attacker who can guess it would. The names of
// files/owned_files.h's TemporaryPathFor, ".atlas-tmp.PID.SERIAL.NAME",
// differ only in SERIAL, one more per call, so one probe gives the next.
#ifndef ATLAS_TESTS_SWEEP_PLANTED_LINK_H_
#define ATLAS_TESTS_SWEEP_PLANTED_LINK_H_

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "files/owned_files.h"

namespace atlas::testing {

inline std::filesystem::path PlantLinkAtNextTemporary(const std::filesystem::path& target,
                                                      const std::filesystem::path& link_to) {
  const std::string probe = TemporaryPathFor(target).filename().string();
  const std::string prefix = std::string(kTemporaryMarker) + std::to_string(::getpid()) + ".";
  EXPECT_EQ(probe.rfind(prefix, 0), 0u) << probe;
  const std::size_t serial_end = probe.find('.', prefix.size());
  EXPECT_NE(serial_end, std::string::npos) << probe;
  const unsigned long next =
      std::stoul(probe.substr(prefix.size(), serial_end - prefix.size())) + 1;
  const std::filesystem::path planted =
      target.parent_path() / (prefix + std::to_string(next) + probe.substr(serial_end));
  std::filesystem::create_symlink(link_to, planted);
  return planted;
}

// Plants a link at `target`'s next temporary name, to a file of someone
// else's beside it, and runs `write`: it must throw Error, leave the link
// alone (not ours to remove) and the link's target with its bytes (opened
// through the link with O_TRUNC, it would be truncated).
template <typename Error, typename Write>
void ExpectALinkAtTheNextTemporaryIsRefused(const std::filesystem::path& target, Write write) {
  const std::filesystem::path theirs = target.parent_path() / "someone-elses-file";
  std::ofstream(theirs) << "theirs";
  const std::filesystem::path planted = PlantLinkAtNextTemporary(target, theirs);
  EXPECT_THROW(write(), Error);
  EXPECT_TRUE(std::filesystem::is_symlink(planted));
  std::ifstream in(theirs);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "theirs");
}

}  // namespace atlas::testing

#endif  // ATLAS_TESTS_SWEEP_PLANTED_LINK_H_
