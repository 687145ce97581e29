// Runs the atlas binary as a user would, capturing exit status, stdout and
// stderr, for the command-line tests.
#ifndef ATLAS_TESTS_ATLAS_RUN_ATLAS_H_
#define ATLAS_TESTS_ATLAS_RUN_ATLAS_H_

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace atlas::testing {

namespace fs = std::filesystem;

struct Result {
  int status;
  std::string out, err;
};

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A scratch directory per test process, removed when the process ends:
// ctest runs test cases in parallel processes, so the pid keeps their files
// apart, and nothing is left in the temporary directory after the suite.
struct ScratchDir {
  ScratchDir()
      : path(fs::temp_directory_path() / ("atlas-cli-test-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  fs::path path;
};

inline fs::path Scratch() {
  static const ScratchDir scratch;
  return scratch.path;
}

// A path in the test process's scratch directory.
inline std::string TempPath(const std::string& name) { return (Scratch() / name).string(); }

// `atlas ARGUMENTS` through the shell (ARGUMENTS is shell text), in the
// working directory `cwd` if one is given, with `environment` ("NAME=value
// …") added.
inline Result RunAtlas(const std::string& arguments, const std::string& cwd = "",
                       const std::string& environment = "") {
  const std::string out = TempPath("atlas.out"), err = TempPath("atlas.err");
  const std::string command = (cwd.empty() ? "" : "cd '" + cwd + "' && ") + environment + " " +
                              std::string(ATLAS_BINARY) + " " + arguments + " >" + out + " 2>" +
                              err;
  const int raw = std::system(command.c_str());
  return {WEXITSTATUS(raw), Slurp(out), Slurp(err)};
}

// True when `err` is exactly one line, "atlas: error: …\n": what the
// program writes to stderr when it refuses.
inline bool IsOneLineError(const std::string& err) {
  return err.rfind("atlas: error: ", 0) == 0 && std::count(err.begin(), err.end(), '\n') == 1 &&
         err.back() == '\n';
}

// The contract for bad input: non-zero exit, nothing on stdout, and
// exactly one line on stderr, "atlas: error: …", that names `named`.
inline void ExpectOneLineError(const std::string& arguments, const std::string& named) {
  const Result r = RunAtlas(arguments);
  EXPECT_NE(r.status, 0) << arguments;
  EXPECT_TRUE(r.out.empty()) << arguments << ": " << r.out;
  EXPECT_TRUE(IsOneLineError(r.err)) << arguments << ": " << r.err;
  EXPECT_NE(r.err.find(named), std::string::npos) << arguments << ": " << r.err;
}

}  // namespace atlas::testing

#endif  // ATLAS_TESTS_ATLAS_RUN_ATLAS_H_
