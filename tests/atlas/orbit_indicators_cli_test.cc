// `atlas orbit` with the chaos indicators: the fields of its JSON, the
// --indicators selection, and one-line errors for bad indicator settings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/indicators.h"
#include "tests/atlas/run_atlas.h"

namespace {

using atlas::testing::Result;
using atlas::testing::RunAtlas;
using atlas::testing::Slurp;
using atlas::testing::TempPath;

// The generic chaotic top of the core tests (λ ≈ 0.13).
const char* kChaotic =
    "orbit --inertia 1,2,3 --mu 1,1,1 --omega 0.5,0.3,0.8 --gamma 0.3,0.5,-0.8 --json";

TEST(OrbitIndicatorsCli, JsonHasEveryIndicatorField) {
  const Result r = RunAtlas(std::string(kChaotic) + " --time 300");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto out = nlohmann::json::parse(r.out);
  ASSERT_TRUE(out["mle"].is_number());
  ASSERT_EQ(out["lyapunov_spectrum"].size(), 6u);
  // The spectrum's first exponent is the MLE (the same column 0), and the
  // splitting's spectrum sums to 0 to round-off.
  double sum = 0;
  for (const auto& l : out["lyapunov_spectrum"]) sum += l.get<double>();
  EXPECT_LT(std::abs(sum), 1e-12);
  EXPECT_EQ(out["lyapunov_spectrum"][0].get<double>(), out["mle"].get<double>());
  // A chaotic orbit: λ well above the integrable ln T / T = 0.019 at T = 300.
  EXPECT_GT(out["mle"].get<double>(), 0.05);
  EXPECT_TRUE(out["fli"].is_number());
  EXPECT_GT(out["megno"].get<double>(), 4.0);  // ≈ λT/2 ≈ 20, far from 2
  for (const char* key : {"rr", "det", "lam", "l_mean", "l_max", "entr", "tt", "rte"}) {
    EXPECT_TRUE(out["rqa"][key].is_number()) << key;
  }
  // Default target rate 5 %: ⌈0.05 M⌉/M of the M = 1496·1497/2 pairs outside
  // the default Theiler window w = 5 (no ties among continuous distances).
  EXPECT_NEAR(out["rqa"]["rr"].get<double>(), 0.05, 1e-6);
  EXPECT_EQ(out["rqa"]["samples"].get<int>(), 1501);  // T/Δs + 1, Δs = 0.2
}

// The fields docs/indicators.md promises for `atlas orbit --json`: the first
// `code` of each table row of its section "The indicators in `atlas orbit
// --json`", a dot naming a member of an object. `opt_in` lists those whose
// row says they are "present only when asked for" (OFLI): absent otherwise.
std::vector<std::string> DocumentedJsonFields(std::vector<std::string>* opt_in) {
  std::istringstream doc(Slurp(std::string(ATLAS_SOURCE_DIR) + "/docs/indicators.md"));
  std::vector<std::string> fields;
  bool inside = false;
  for (std::string line; std::getline(doc, line);) {
    if (line.rfind("## ", 0) == 0) inside = line == "## The indicators in `atlas orbit --json`";
    if (!inside || line.rfind("| `", 0) != 0) continue;
    fields.push_back(line.substr(3, line.find('`', 3) - 3));
    if (line.find("present only when asked for") != std::string::npos) {
      opt_in->push_back(fields.back());
    }
  }
  return fields;
}

TEST(OrbitIndicatorsCli, JsonHasEveryFieldTheDocsPromise) {
  std::vector<std::string> opt_in;
  const std::vector<std::string> fields = DocumentedJsonFields(&opt_in);
  ASSERT_FALSE(fields.empty()) << "docs/indicators.md: no table of the JSON's fields";
  EXPECT_EQ(opt_in, std::vector<std::string>{"ofli"});  // the one opt-in indicator
  // Every indicator computed: every field a value, none null.
  const Result all = RunAtlas(std::string(kChaotic) + " --time 50 --indicators all,gali,ofli");
  ASSERT_EQ(all.status, 0) << all.err;
  const auto out = nlohmann::json::parse(all.out);
  // Only MLE: the same fields present but the opt-in ones, the others null.
  const Result one = RunAtlas(std::string(kChaotic) + " --time 50 --indicators mle");
  ASSERT_EQ(one.status, 0) << one.err;
  const auto mle_only = nlohmann::json::parse(one.out);
  for (const std::string& field : fields) {
    const std::string top = field.substr(0, field.find('.'));
    ASSERT_TRUE(out.contains(top)) << field;
    const bool asked_only = std::find(opt_in.begin(), opt_in.end(), field) != opt_in.end();
    EXPECT_EQ(mle_only.contains(top), !asked_only) << field;
    const nlohmann::json* value = &out[top];
    if (top != field) {
      ASSERT_TRUE(value->contains(field.substr(top.size() + 1))) << field;
      value = &(*value)[field.substr(top.size() + 1)];
    }
    EXPECT_FALSE(value->is_null()) << field;
  }
  // And the other way round for the indicators' objects: each member is in
  // the table, so a table that lost rows (or was not parsed) fails here.
  for (const char* object : {"gali", "rqa"}) {
    for (const auto& member : out[object].items()) {
      const std::string field = std::string(object) + "." + member.key();
      EXPECT_NE(std::find(fields.begin(), fields.end(), field), fields.end())
          << field << " is not in docs/indicators.md";
    }
  }
  // Y(T) of a chaotic orbit grows like λT (λ ≈ 0.13, T = 50: 6.4 measured)
  // and ⟨Y⟩, its running mean, lags behind (4.2): Y is not ⟨Y⟩ renamed.
  EXPECT_GT(out["megno_y"].get<double>(), out["megno"].get<double>());
  EXPECT_TRUE(mle_only["megno_y"].is_null());
}

TEST(OrbitIndicatorsCli, HelpNamesEveryRegistryRow) {
  // The help is built from the registry: a new row (as OFLI was) is named
  // without touching the command line, and "all" is said to be the rows in it.
  const Result r = RunAtlas("orbit --help");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const atlas::IndicatorInfo& row : atlas::kIndicatorTable) {
    EXPECT_NE(r.out.find(std::string(row.name)), std::string::npos) << row.name;
  }
  EXPECT_NE(r.out.find("mle,lyapunov_spectrum,fli,megno,rqa (all: these"), std::string::npos)
      << r.out;
}

TEST(OrbitIndicatorsCli, SelectionLeavesTheOthersNull) {
  const Result r = RunAtlas(std::string(kChaotic) + " --time 50 --indicators mle");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto out = nlohmann::json::parse(r.out);
  EXPECT_TRUE(out["mle"].is_number());
  EXPECT_TRUE(out["lyapunov_spectrum"].is_null());
  EXPECT_TRUE(out["fli"].is_null());
  EXPECT_TRUE(out["megno"].is_null());
  EXPECT_TRUE(out["rqa"].is_null());
  EXPECT_EQ(out["indicators"], "mle");
  // The invariants are still watched in the same pass.
  EXPECT_TRUE(out["invariants"].contains("energy"));
}

TEST(OrbitIndicatorsCli, SelectionDoesNotChangeTheOrbit) {
  // Fixed-step schedule: the same steps whatever is selected, so the final
  // state and the MLE agree (the MLE to the QR's round-off).
  const Result all = RunAtlas(std::string(kChaotic) + " --time 100");
  const Result mle = RunAtlas(std::string(kChaotic) + " --time 100 --indicators mle");
  ASSERT_EQ(all.status, 0) << all.err;
  ASSERT_EQ(mle.status, 0) << mle.err;
  const auto a = nlohmann::json::parse(all.out), m = nlohmann::json::parse(mle.out);
  EXPECT_EQ(a["final_state"], m["final_state"]);
  EXPECT_NEAR(a["mle"].get<double>(), m["mle"].get<double>(), 1e-10);
}

TEST(OrbitIndicatorsCli, SpectrumIsSortedDescending) {
  // A generic body at T = 20: the QR's columns come out as 0.0552, 0.0514,
  // -0.0062, 0.0135, … (the third and fourth out of order) before sorting.
  const Result r = RunAtlas(
      "orbit --inertia 1,1.7,0.6 --mu 0.3,-0.2,0.9 --omega 0.3,0.2,0.5 --gamma 0.6,0,0.8 "
      "--time 20 --indicators lyapunov_spectrum,mle --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto out = nlohmann::json::parse(r.out);
  const std::vector<double> spectrum = out["lyapunov_spectrum"].get<std::vector<double>>();
  ASSERT_EQ(spectrum.size(), 6u);
  EXPECT_TRUE(std::is_sorted(spectrum.rbegin(), spectrum.rend())) << out["lyapunov_spectrum"];
  // The MLE (Benettin's column 0) is one of the six, to the bit.
  EXPECT_NE(std::find(spectrum.begin(), spectrum.end(), out["mle"].get<double>()), spectrum.end());
}

TEST(OrbitIndicatorsCli, JsonInputsRunTheOrbitAgain) {
  // Every option away from its default: a command line built from the
  // JSON's "inputs" alone must give the same JSON, every bit of it.
  const Result first = RunAtlas(
      "orbit --inertia 1,2,3 --mu 1,1,1 --omega 0.5,0.3,0.8 --gamma 0.3,0.5,-0.8 --time 30 "
      "--integrator dopri5 --dt 0.02 --rtol 1e-9 --atol 1e-11 --tau 0.5 --transient 2 "
      "--indicators mle,fli,megno,rqa,gali --rqa-interval 0.2 --rqa-epsilon 0.3 --theiler 3 "
      "--rqa-min-diagonal 7 --rqa-min-vertical 3 --rqa-min-white 4 --gali-k 3 "
      "--gali-threshold 1e-10 --json");
  ASSERT_EQ(first.status, 0) << first.err;
  const auto out = nlohmann::json::parse(first.out);
  const auto& in = out["inputs"];
  auto vec = [](const nlohmann::json& v) {
    char text[100];
    std::snprintf(text, sizeof text, "%.17g,%.17g,%.17g", v[0].get<double>(), v[1].get<double>(),
                  v[2].get<double>());
    return std::string(text);
  };
  auto number = [](const nlohmann::json& v) {
    char text[40];
    std::snprintf(text, sizeof text, "%.17g", v.get<double>());
    return std::string(text);
  };
  ASSERT_EQ(in["rqa"]["threshold"], "fixed");
  const std::string again =
      "orbit --inertia " + vec(in["inertia"]) + " --mu " + vec(in["mu"]) + " --omega " +
      vec(in["omega_0"]) + " --gamma " + vec(in["gamma_0"]) + " --time " + number(in["time"]) +
      " --integrator " + in["integrator"]["name"].get<std::string>() + " --dt " +
      number(in["integrator"]["dt"]) + " --rtol " + number(in["integrator"]["rtol"]) + " --atol " +
      number(in["integrator"]["atol"]) + " --tau " + number(in["renormalization_interval"]) +
      " --transient " + number(in["transient"]) + " --indicators " +
      in["indicators"].get<std::string>() + " --rqa-interval " +
      number(in["rqa"]["sample_interval"]) + " --rqa-epsilon " + number(in["rqa"]["epsilon"]) +
      " --theiler " + std::to_string(in["rqa"]["theiler_window"].get<int>()) +
      " --rqa-min-diagonal " + std::to_string(in["rqa"]["min_diagonal"].get<int>()) +
      " --rqa-min-vertical " + std::to_string(in["rqa"]["min_vertical"].get<int>()) +
      " --rqa-min-white " + std::to_string(in["rqa"]["min_white"].get<int>()) + " --gali-k " +
      std::to_string(in["gali"]["k"].get<int>()) + " --gali-threshold " +
      number(in["gali"]["threshold"]) + " --json";
  const Result second = RunAtlas(again);
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_EQ(second.out, first.out) << again;
  // And the echo is the input, not a default: T, τ and k as given above.
  EXPECT_EQ(in["time"], 30.0);
  EXPECT_EQ(in["renormalization_interval"], 0.5);
  EXPECT_EQ(in["gali"]["k"], 3);
  EXPECT_EQ(in["rqa"]["min_white"], 4);
  EXPECT_EQ(out["version"].get<std::string>().empty(), false);
}

TEST(OrbitIndicatorsCli, BadIndicatorSettingsGiveOneLineErrors) {
  const std::pair<const char*, const char*> cases[] = {
      {"orbit --indicators mle,chaos", "chaos"},       {"orbit --indicators ,", "empty"},
      {"orbit --time 10 --transient 20", "transient"}, {"orbit --rqa-rate 1.5", "recurrence_rate"},
      {"orbit --tau 0", "renormalization_interval"},   {"orbit --theiler 0", "theiler"},
  };
  for (const auto& [arguments, named] : cases) {
    atlas::testing::ExpectOneLineError(arguments, named);
  }
}

}  // namespace
