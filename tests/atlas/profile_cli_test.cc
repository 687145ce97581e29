// `atlas profile`: an integrable body is regular at every energy, the CSV is
// the JSON, the figure is written, and bad input is answered with one line
// and no file. (A profile of an atlas cell against the run's rows, and its
// netCDF read by xarray: tools/check_profile_output.py.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/atlas/run_atlas.h"

namespace {

using atlas::testing::Result;
using atlas::testing::RunAtlas;
using atlas::testing::Slurp;
using atlas::testing::TempPath;

TEST(ProfileCli, ALagrangeTopHasNoChaosAtAnyEnergy) {
  // I = (1, 1, 0.5), μ = e3: Lagrange's integrable top. Five energies from
  // near the hanging equilibrium (h = −1) to far above the upright one
  // (h = 1), 8 samples of T = 200 each: every sample's finite-time MLE is
  // below the chaos threshold, so f = 0, its lower Wilson bound 0 and the
  // onset never, computed from the samples (nothing consults the regime).
  const Result r = RunAtlas(
      "profile --inertia 1,1,0.5 --mu 0,0,1 --energy -0.75:9:5 --samples 8 --time 200 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto out = nlohmann::json::parse(r.out);
  ASSERT_EQ(out["energy"].size(), 5u);
  // −0.75 + k·(9 + 0.75)/4: the range's ends exactly.
  EXPECT_EQ(out["energy"][0].get<double>(), -0.75);
  EXPECT_EQ(out["energy"][4].get<double>(), 9.0);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(out["n_ok"][k].get<double>(), 8) << k;
    EXPECT_EQ(out["chaotic_fraction"][k].get<double>(), 0.0) << k;
    EXPECT_EQ(out["chaotic_fraction_lower"][k].get<double>(), 0.0) << k;
  }
  EXPECT_EQ(out["onset"]["status"], "never");
  EXPECT_TRUE(out["onset"]["energy"].is_null());
}

TEST(ProfileCli, CsvHasTheJsonsNumbersAndRelativeEnergiesNameTheirH) {
  // |μ| = 2: the relative values 0.5, 1 and 3 are h = −1, 0 and 4.
  const std::string csv = TempPath("profile.csv");
  const Result r = RunAtlas(
      "profile --inertia 1,1.75,0.75 --mu 0,0,2 --energy 0.5,1,3 --relative --samples 4 "
      "--time 20 --json --csv " +
      csv);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto out = nlohmann::json::parse(r.out);
  EXPECT_EQ(out["energy"], nlohmann::json({-1.0, 0.0, 4.0}));
  EXPECT_EQ(out["energy_value"], nlohmann::json({0.5, 1.0, 3.0}));
  std::istringstream lines(Slurp(csv));
  std::string header, line;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("energy,energy_value,chaotic_fraction,", 0), 0u) << header;
  for (std::size_t k = 0; k < 3; ++k) {
    ASSERT_TRUE(std::getline(lines, line));
    // The 7th field is mle_mean (after energy, energy_value and f with its
    // two bounds): %.17g reads back to the JSON's double exactly.
    std::istringstream fields(line);
    std::string field;
    for (int n = 0; n < 6; ++n) std::getline(fields, field, ',');
    EXPECT_EQ(std::stod(field), out["mle_mean"][k].get<double>()) << line;
  }
  EXPECT_FALSE(std::getline(lines, line));  // a row per energy, no more
  std::remove(csv.c_str());
}

#if ATLAS_WITH_RENDER
TEST(ProfileCli, FigureIsWrittenAsPngPdfAndSvg) {
  const std::string run = "profile --inertia 1,1.75,0.75 --energy -0.5,1,3 --samples 4 --time 20 ";
  // Each format's signature: PNG's "PNG" at byte 1, "%PDF-" at 0, "<svg" somewhere.
  const std::pair<const char*, const char*> formats[] = {
      {"profile.png", "PNG"}, {"profile.pdf", "%PDF-"}, {"profile.svg", "<svg"}};
  for (const auto& [name, signature] : formats) {
    const std::string path = TempPath(name);
    const Result r = RunAtlas(run + "--figure " + path);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(Slurp(path).substr(0, 400).find(signature), std::string::npos) << name;
    std::remove(path.c_str());
  }
}
#endif

TEST(ProfileCli, BadInputGivesOneLineErrorsAndNoFile) {
  const std::pair<const char*, const char*> cases[] = {
    {"--energy 1,0.5", "must increase, got 0.5 after 1"},
    {"--energy -1,0.5", "must exceed -|mu| = -1"},  // −|μ| = −1: the empty surface
    {"--energy -3,0.5 --mu 0,0,2", "must exceed -|mu| = -2"},
    {"--energy 0,1 --relative", "relative energy, 0, must exceed 0"},
    {"--energy 1,x", "--energy"},
    {"--energy 2:1:3", "FROM < TO"},
    {"--energy 0:1:1", "COUNT"},
    {"--energy 0:1:3 --spacing log", "FROM > 0"},
    {"--energy 0,1 --spacing log", "--energy"},
    {"--spacing cubic", "--spacing"},
    {"--cell 1", "--cell"},
    {"--cell -1,0", "--cell"},
    {"--cell 0.5,1", "--cell"},
    {"--panel -1", "--panel"},
    {"--samples 0", "ensemble.samples"},
    {"--time 0", "integration.time"},
    {"--integrator euler", "unknown integrator"},
    {"--set grid.nx=0", "grid.nx"},
    {"--config /nonexistent/energy.toml", "/nonexistent/energy.toml"},
    {"--inertia 1,0,1", "--inertia"},
    {"--output profile.csv", "--output"},
#if ATLAS_WITH_RENDER
    {"--figure profile.jpg", "--figure"},
    // The figure is drawn before anything is written: no indicators, no f(h).
    {"--set layers.indicators=false --figure profile.png", "no energy has a chaotic fraction"},
#endif
  };
  const std::string nc = TempPath("bad.nc"), csv = TempPath("bad.csv");
  for (const auto& [arguments, named] : cases) {
    const std::string given = arguments;
    std::string line = "profile " + given;
    // Short orbits where the case does not set them; and every case but the
    // --output one asks for the netCDF and CSV files, neither of which may
    // appear (nor the figure of the --figure cases).
    if (given.find("--samples") == std::string::npos) line += " --samples 2";
    if (given.find("--time") == std::string::npos) line += " --time 5";
    if (given.find("--output") == std::string::npos) line += " --output " + nc + " --csv " + csv;
    atlas::testing::ExpectOneLineError(line, named);
    EXPECT_FALSE(std::filesystem::exists(nc)) << arguments;
    EXPECT_FALSE(std::filesystem::exists(csv)) << arguments;
    EXPECT_FALSE(std::filesystem::exists("profile.png")) << arguments;
    EXPECT_FALSE(std::filesystem::exists("profile.csv")) << arguments;
  }
}

}  // namespace
