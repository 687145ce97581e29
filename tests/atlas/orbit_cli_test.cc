// The command line as a user meets it: exit status, one-line errors on
// stderr, nothing on stdout for bad input, and the JSON fields README.md documents.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "tests/atlas/run_atlas.h"

namespace {

using atlas::testing::ExpectOneLineError;
using atlas::testing::Result;
using atlas::testing::RunAtlas;
using atlas::testing::Slurp;
using atlas::testing::TempPath;

TEST(OrbitCli, BadInputGivesOneLineErrorAndNothingOnStdout) {
  const std::array<std::pair<const char*, const char*>, 8> cases = {{
      {"orbit --inertia 1,-2,3", "I2"},
      {"orbit --inertia 1,nan,3", "--inertia"},
      {"orbit --inertia 1,inf,3", "--inertia"},
      {"orbit --gamma 0,0,0", "--gamma"},
      {"orbit --time -1", "--time"},
      {"orbit --time inf", "--time"},
      {"orbit --integrator leapfrog", "leapfrog"},
      {"orbit --mu 1,2", "--mu"},
  }};
  for (const auto& [arguments, named] : cases) {
    atlas::testing::ExpectOneLineError(arguments, named);
  }
}

// A bare `atlas orbit` integrates the spherical top without a field for
// T = 10: a real run, but not of any body the user named, so a note says
// what was taken; given the body and the state, nothing is said.
TEST(OrbitCli, NamesTheDefaultsItTakesInANote) {
  const Result bare = RunAtlas("orbit --json");
  ASSERT_EQ(bare.status, 0) << bare.err;
  EXPECT_EQ(bare.err,
            "atlas: note: not given, so taken as --inertia 1,1,1 --mu 0,0,0 --omega 1,0,0 "
            "--gamma 0,0,1 --time 10 (a spherical top, no field)\n");
  EXPECT_EQ(nlohmann::json::parse(bare.out)["regime"], "spherical");
  const Result some = RunAtlas("orbit --inertia 1,2,3 --mu 0,0,1 --time 1 --json");
  ASSERT_EQ(some.status, 0) << some.err;
  EXPECT_EQ(some.err, "atlas: note: not given, so taken as --omega 1,0,0 --gamma 0,0,1\n");
  const Result full =
      RunAtlas("orbit --inertia 1,2,3 --mu 0,0,1 --omega 0,1,0 --gamma 0,0,1 --json");
  ASSERT_EQ(full.status, 0) << full.err;
  EXPECT_EQ(full.err, "");  // T alone left at 10 is an ordinary setting, as --dt is
}

TEST(OrbitCli, JsonReportsExactlyTheHoldingInvariants) {
  // The Kovalevskaya top at unnormalised scale: energy, casimir, area and
  // kovalevskaya hold, and nothing else may be reported.
  const Result r = RunAtlas(
      "orbit --inertia 4,4,2 --mu 1.5,0,0 --omega 0.3,0.2,0.5 --gamma 0.6,0,0.8 "
      "--time 20 --integrator lie_poisson6 --dt 0.005 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto out = nlohmann::json::parse(r.out);
  EXPECT_EQ(out["regime"], "kovalevskaya");
  std::vector<std::string> names;
  for (const auto& [name, track] : out["invariants"].items()) {
    names.push_back(name);
    // T = 20 at dt = 0.005 with a 6th-order method: drift ~1e-12.
    EXPECT_LT(track["max_abs_drift"].get<double>(), 1e-9) << name;
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"area", "casimir", "energy", "kovalevskaya"}));
  // H = ½(4·0.09 + 4·0.04 + 2·0.25) − 1.5·0.6 = 0.51 − 0.9.
  EXPECT_NEAR(out["invariants"]["energy"]["initial"].get<double>(), -0.39, 1e-15);
  EXPECT_EQ(out["final_state"]["omega"].size(), 3u);
  EXPECT_EQ(out["final_state"]["gamma"].size(), 3u);
}

TEST(OrbitCli, RecognisesCasesInPermutedAxesAndConservesTheirIntegrals) {
  // Kovalevskaya with the symmetry axis on e1: I2 = I3 = 2I1 and μ in the
  // e2–e3 plane; and Lagrange with the symmetry axis on e2: I1 = I3, μ ∥ e2.
  // Each is recognised, and its integral (evaluated in the case's own
  // frame) is conserved by the 6th-order splitting at dt = 0.005 over T = 20
  // to ~1e-12 (1e-9 bound as above); in the body frame neither formula is.
  struct Case {
    const char* arguments;
    const char* regime;
  };
  for (const Case& c : {Case{"--inertia 1.5,3,3 --mu 0,0.9,-1.2", "kovalevskaya"},
                        Case{"--inertia 2.5,1.2,2.5 --mu 0,-0.8,0", "lagrange"}}) {
    const Result r = RunAtlas(std::string("orbit ") + c.arguments +
                              " --omega 0.3,-0.4,0.5 --gamma 0.48,0.6,0.64 --time 20"
                              " --integrator lie_poisson6 --dt 0.005 --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto out = nlohmann::json::parse(r.out);
    EXPECT_EQ(out["regime"], c.regime) << c.arguments;
    ASSERT_TRUE(out["invariants"].contains(c.regime)) << c.arguments;
    EXPECT_LT(out["invariants"][c.regime]["max_abs_drift"].get<double>(), 1e-9) << c.arguments;
    EXPECT_EQ(out["invariants"].size(), 4u) << c.arguments;  // energy, casimir, area and it
  }
}

TEST(OrbitCli, PlotWritesThePoissonSpherePng) {
  if (!ATLAS_WITH_RENDER)
    GTEST_SKIP() << "built without rendering; see PlotWithoutRenderingIsAnError";
  const std::string png = TempPath("orbit_plot.png");
  const Result r = RunAtlas(
      "orbit --inertia 2,2,1 --mu 1,0,0 --omega 0.3,0.2,1 --gamma 0.6,0,-0.8 --time 5 "
      "--indicators mle --plot " +
      png);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string bytes = Slurp(png);
  // The PNG signature, then IHDR: width and height big-endian at bytes 16–23:
  // the plot is 252 pt (3.5 in) wide, 1050 px at 300 dpi, and a little taller
  // than wide for its time colour bar.
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  auto be32 = [&](int at) {
    return (static_cast<unsigned char>(bytes[at]) << 24) |
           (static_cast<unsigned char>(bytes[at + 1]) << 16) |
           (static_cast<unsigned char>(bytes[at + 2]) << 8) |
           static_cast<unsigned char>(bytes[at + 3]);
  };
  EXPECT_EQ(be32(16), 1050);
  EXPECT_GT(be32(20), 1050);
  std::remove(png.c_str());
}

TEST(OrbitCli, PlotFormatFollowsTheExtension) {
  const std::string orbit =
      "orbit --inertia 2,2,1 --mu 1,0,0 --omega 0.3,0.2,1 --gamma 0.6,0,-0.8 --time 2 --plot ";
  if (!ATLAS_WITH_RENDER) {
    ExpectOneLineError(orbit + TempPath("p.svg"), "without rendering");
    return;
  }
  for (const char* ext : {"svg", "pdf"}) {
    const std::string path = TempPath(std::string("orbit_plot.") + ext);
    const Result r = RunAtlas(orbit + path);
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string bytes = Slurp(path);
    EXPECT_NE(bytes.find(ext == std::string("svg") ? "<svg" : "%PDF-"), std::string::npos) << ext;
    std::remove(path.c_str());
  }
  // An extension that names no format: one line, before any work, no file.
  const std::string jpg = TempPath("orbit_plot.jpg");
  ExpectOneLineError(orbit + jpg, "unknown figure format '.jpg'");
  EXPECT_FALSE(std::filesystem::exists(jpg));
}

// `atlas orbit ARGS` (argv words) to its end: its exit status and its peak
// resident memory in bytes (wait4's ru_maxrss, of this child alone).
std::pair<int, double> StatusAndPeakMemory(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {ATLAS_BINARY, "orbit"};
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> c_argv;
    for (std::string& a : argv) c_argv.push_back(a.data());
    c_argv.push_back(nullptr);
    std::freopen("/dev/null", "w", stdout);
    ::execv(c_argv[0], c_argv.data());
    ::_exit(127);
  }
  int status = 0;
  struct rusage usage {};
  ::wait4(pid, &status, 0, &usage);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128, 1024.0 * usage.ru_maxrss};
}

// --output streams its rows into the temporary file: the peak memory of an
// orbit of 5·10^5 steps is that of one of 5·10^3. Held in memory, each row
// (t, Omega, Gamma and three invariants: 10 doubles and the vector's slack)
// took 80-160 bytes, 40-80 MB for the long orbit; streamed, the difference
// is the netCDF library's chunk cache, a few MB.
TEST(OrbitCli, OutputStreamsInBoundedMemory) {
#if defined(__SANITIZE_ADDRESS__) || defined(__has_feature)
#if defined(__SANITIZE_ADDRESS__) || __has_feature(address_sanitizer)
  // AddressSanitizer keeps freed memory in its quarantine (256 MB by
  // default) before reusing it, so the peak grows with everything the orbit
  // ever allocated, streamed or not: the peak measures ASan there.
  GTEST_SKIP() << "peak memory under AddressSanitizer counts its quarantine";
#endif
#endif
  const std::string file = TempPath("stream.nc");
  const auto run = [&](const char* time) {
    return StatusAndPeakMemory({"--inertia", "1,2,3", "--mu", "0.3,0.2,0.9", "--omega",
                                "0.5,0.3,0.8", "--gamma", "0,0,1", "--time", time, "--dt", "0.01",
                                "--indicators", "mle", "--output", file});
  };
  const auto [short_status, short_peak] = run("50");  // 5·10^3 steps
  const auto [long_status, long_peak] = run("5000");  // 5·10^5 steps
  ASSERT_EQ(short_status, 0);
  ASSERT_EQ(long_status, 0);
  EXPECT_LT(long_peak - short_peak, 16e6) << short_peak << " -> " << long_peak << " bytes";
  // The streamed rows are every step: a CSV of T = 50 holds x0 and 5000 rows.
  const Result dump = RunAtlas(
      "orbit --inertia 1,2,3 --mu 0.3,0.2,0.9 --omega 0.5,0.3,0.8 "
      "--time 50 --dt 0.01 --indicators mle --output " +
      TempPath("stream.csv"));
  ASSERT_EQ(dump.status, 0) << dump.err;
  const std::string csv = Slurp(TempPath("stream.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 5001);  // header, x0, 5000 steps
}

TEST(OrbitCli, ListsIntegrators) {
  const Result r = RunAtlas("--list-integrators");
  ASSERT_EQ(r.status, 0);
  for (const char* name :
       {"dopri5", "rkf78", "rk4", "lie_poisson2", "lie_poisson4", "lie_poisson6"}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
  }
}

}  // namespace
