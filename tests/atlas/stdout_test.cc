// Every command whose output is stdout fails when stdout fails, as
// coreutils' commands do: with stdout on /dev/full (every write ENOSPC) or
// closed (EBADF), the exit status is non-zero and stderr holds one line
// "atlas: error: cannot write to standard output (…)". Each command is
// first run with stdout on a file, so that it is known to print something
// and to succeed when stdout works.
#include <string>
#include <vector>

#include "sweep/results/result.h"
#include "tests/atlas/run_atlas.h"

namespace {

using atlas::testing::Slurp;
using atlas::testing::TempPath;

struct Outcome {
  int status;
  std::string err;
};

// `atlas ARGUMENTS` with stdout redirected by `redirection` (shell text).
Outcome RunWithStdout(const std::string& arguments, const std::string& redirection) {
  const std::string err = TempPath("stdout-test.err");
  const int raw = std::system(
      (std::string(ATLAS_BINARY) + " " + arguments + " " + redirection + " 2>" + err).c_str());
  return {WEXITSTATUS(raw), Slurp(err)};
}

TEST(Stdout, EveryCommandThatPrintsFailsWhenStdoutFails) {
  const std::vector<std::string> commands = {
      "schema",
      "schema --markdown",
      "--help",
      "run --help",
      "--version",
      "--list-integrators",
      "plan --cells 1 --set grid.nx=2 --set grid.ny=2 --set ensemble.samples=1",
      "orbit --inertia 1,2,3 --mu 0,0,1 --omega 1,0,0 --gamma 0,0,1 --time 1 --json",
      "balance --inertia 2,2,1 --mu 1,0,0 --energy 1.5 --json --starts 1 --drift-time 0",
      "section --samples 1 --time 5 --json",
      "control --delta 10 --intervals 4 --json",
  };
  int tried = 0, refused = 0;
  for (const std::string& command : commands) {
    const std::string out = TempPath("stdout-test.out");
    const Outcome works = RunWithStdout(command, ">" + out);
    ASSERT_EQ(works.status, 0) << command << ": " << works.err;
    ASSERT_FALSE(Slurp(out).empty()) << command << " prints nothing";
    for (const char* redirection : {">/dev/full", ">&-"}) {
      const Outcome r = RunWithStdout(command, redirection);
      ++tried;
      const std::string expected = "atlas: error: cannot write to standard output (";
      const bool one_line = atlas::testing::IsOneLineError(r.err) && r.err.rfind(expected, 0) == 0;
      EXPECT_NE(r.status, 0) << command << " " << redirection;
      EXPECT_TRUE(one_line) << command << " " << redirection << ": " << r.err;
      // The reason, where stdio kept it; "write error" where an earlier
      // write failed and its errno is gone (coreutils says no more then).
      const std::string reason =
          std::string(redirection) == ">&-" ? "Bad file descriptor" : "No space left on device";
      EXPECT_TRUE(r.err.find(reason) != std::string::npos ||
                  r.err.find("(write error)") != std::string::npos)
          << command << " " << redirection << ": " << r.err;
      if (r.status != 0 && one_line) ++refused;
    }
  }
  ::testing::Test::RecordProperty("tried", tried);
  ::testing::Test::RecordProperty("refused_in_one_line", refused);
  std::printf("stdout failures: %d tried, %d refused in one line\n", tried, refused);
}

// A command that writes nothing to stdout does not fail for a closed one
// (coreutils' rule: closing a stdout never written to is no error), and a
// closed stdout does not become the descriptor of a file the run writes.
TEST(Stdout, AClosedStdoutIsNoErrorForACommandThatDoesNotPrint) {
  const std::string dir = TempPath("stdout-closed-run");
  const Outcome r = RunWithStdout(
      "run --set grid.nx=1 --set grid.ny=1 --set ensemble.samples=1 --set integration.time=5 "
      "--out " +
          dir + " --no-render --quiet",
      ">&-");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  // The result is whole: nothing meant for stdout went into one of its files.
  atlas::VerifiedResult verified;
  std::string problem;
  EXPECT_TRUE(atlas::VerifyResult(dir, &verified, &problem)) << problem;
  const std::string csv = Slurp(dir + "/atlas.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 1 * 1 * 2);  // header, 1 cell × 2 panels
}

}  // namespace
