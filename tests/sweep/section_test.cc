#include "sweep/evaluation/section.h"

#include <gtest/gtest.h>
#include <netcdf.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

#include "core/integrator.h"
#include "core/invariants.h"
#include "sweep/evaluation/cell.h"
#include "sweep/results/cell_codec.h"

namespace atlas {
namespace {

SectionOptions Small(const Body& body) {
  SectionOptions options;
  options.body = body;
  options.samples = 3;
  options.orbit.indicators.time = 60;
  return options;
}

TEST(Section, OrbitsAreThoseOfAnalyseOrbitBitForBit) {
  // The recorder only watches the pass: every orbit of the section is the
  // orbit AnalyseOrbit gives alone from the same draw, to the last bit.
  const SectionOptions options = Small({{1, 1.7, 0.6}, {0.3, -0.2, 0.9}});
  const SectionResult section = ComputeSection(options);
  ASSERT_EQ(section.orbits.size(), 3u);
  SweepConfig sampler;
  sampler.energy = {options.energy};
  sampler.seed = options.seed;
  for (const SectionOrbit& orbit : section.orbits) {
    ASSERT_TRUE(orbit.on_surface);
    const std::optional<State> x0 =
        DrawSample(sampler, options.body, {.i = 0, .j = 0}, orbit.sample);
    ASSERT_TRUE(x0);
    EXPECT_EQ(orbit.orbit.initial_state, *x0);
    const OrbitAnalysis alone = AnalyseOrbit(options.body, *x0, options.orbit);
    EXPECT_EQ(orbit.orbit.final_state, alone.final_state);
    EXPECT_EQ(orbit.orbit.indicators.mle, alone.indicators.mle);
    EXPECT_EQ(orbit.orbit.indicators.fli, alone.indicators.fli);
    EXPECT_GT(orbit.crossings.size(), 0u);
  }
}

TEST(Section, OfACellHasTheCellsOrbitsExactly) {
  // SectionOptionsForCell redoes the cell's ensemble: the same draws and the
  // same engine options, so every sample's initial state, MLE, FLI and MEGNO
  // are the cell's per-sample values to the last bit, and so (summed in
  // sample order) is the cell's mle_mean — under each of the measures.
  for (const char* measure : {"microcanonical", "legacy", "leaf"}) {
    SweepConfig config;
    config.nx = 4;
    config.ny = 4;
    config.samples = 3;
    config.time = 30;
    config.measure = *EnsembleMeasureFromName(measure);
    if (config.measure == EnsembleMeasure::kLeaf) config.area = 0.5;
    CellEvaluator evaluator(config);
    const CellResult cell = evaluator.Evaluate({.panel = 0, .i = 2, .j = 1});
    ASSERT_EQ(StatusText(cell), "ok") << measure;
    const SectionResult section =
        ComputeSection(SectionOptionsForCell(config, {.panel = 0, .i = 2, .j = 1}));
    ASSERT_EQ(section.orbits.size(), 3u);
    double mle = 0;
    for (const SectionOrbit& orbit : section.orbits) {
      const int s = orbit.sample;
      const State& x0 = orbit.orbit.initial_state;
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(x0[k], cell.GetSample(Col("omega_0"), s, k)) << measure;
        EXPECT_EQ(x0[3 + k], cell.GetSample(Col("gamma_0"), s, k)) << measure;
      }
      EXPECT_EQ(orbit.orbit.indicators.mle, cell.GetSample(Col("sample_mle"), s));
      EXPECT_EQ(orbit.orbit.indicators.fli, cell.GetSample(Col("sample_fli"), s));
      EXPECT_EQ(orbit.orbit.indicators.megno, cell.GetSample(Col("sample_megno"), s));
      mle += orbit.orbit.indicators.mle;
    }
    EXPECT_EQ(mle / 3, cell.Get(Col("mle_mean"))) << measure;
  }
}

TEST(Section, CsvHasARowPerCrossing) {
  const SectionResult section = ComputeSection(Small({{2, 2, 1}, {1, 0, 0}}));
  const std::string csv = section.ToCsv();
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line,
            "sample,crossing,t,omega_1,omega_2,omega_3,gamma_1,gamma_2,gamma_3,mle,fli,megno");
  int rows = 0;
  while (std::getline(lines, line)) {
    ++rows;
    // Γ3 = 0 to round-off in column 9 (gamma_3), printed to 17 digits.
    std::istringstream fields(line);
    std::string field;
    for (int column = 0; column < 9; ++column) std::getline(fields, field, ',');
    EXPECT_LT(std::abs(std::stod(field)), 1e-15) << line;
  }
  EXPECT_EQ(rows, section.CrossingCount());
  EXPECT_GT(rows, 10);  // 3 orbits × 60 time units, Γ turning every few
}

TEST(Section, DrawOnALeafHasTheAreaAndTheEnergyAndTheLegacySweepsGamma) {
  // Ω = (ℓ/|Γ|²_I) Γ + w, w ⊥_I Γ: ⟨IΩ, Γ⟩ = ℓ and ½⟨IΩ, Ω⟩ = h + ⟨μ, Γ⟩,
  // both to a few ulp of the terms (|ℓ|, |h| ≲ 2 here: 1e-14 is ~50 ulp).
  SectionOptions options = Small({{1, 1.6, 2.3}, {0.3, 0.2, 0.9}});
  options.energy = 0.5;
  SweepConfig sampler;
  sampler.energy = {options.energy};
  sampler.seed = options.seed;
  sampler.measure = EnsembleMeasure::kLegacy;  // the draws that DrawLegacyOnLeaf moves
  auto on_leaf = [&](int sample, double area) {
    return DrawLegacyOnLeaf(options.body, options.energy, area, options.seed, options.cell.i,
                            options.cell.j, sample);
  };
  for (double area : {0.0, 0.3, -1.1}) {
    for (int sample = 0; sample < 8; ++sample) {
      const std::optional<State> x = on_leaf(sample, area);
      ASSERT_TRUE(x);
      const Vec3 omega = x->head<3>(), gamma = x->tail<3>();
      EXPECT_NEAR(options.body.inertia.cwiseProduct(omega).dot(gamma), area, 1e-14);
      EXPECT_NEAR(Energy(options.body, x->data()), options.energy, 1e-14);
      EXPECT_NEAR(gamma.norm(), 1.0, 1e-15);
      // Where the legacy sampler's first draw fits the leaf, Γ is its Γ.
      const std::optional<State> sweep =
          DrawSample(sampler, options.body, {.i = 0, .j = 0}, sample);
      const Vec3 g = sweep->tail<3>();
      const double across2 = 2 * (options.energy + options.body.mu.dot(g)) -
                             area * area / g.dot(options.body.inertia.cwiseProduct(g));
      if (across2 > 0) {
        EXPECT_EQ(gamma, g) << sample;
      }
    }
  }
  // ℓ² beyond 2K·|Γ|²_I everywhere (K ≤ h + |μ| ≈ 1.47, |Γ|²_I ≤ 2.3): no draw.
  EXPECT_FALSE(on_leaf(0, 10.0));
  // With --area and a measure other than "leaf" (here the default,
  // microcanonical) the section's orbits start from these legacy draws moved
  // onto the leaf, not from that measure's draws.
  options.area = 0.3;
  ASSERT_EQ(options.measure, EnsembleMeasure::kMicrocanonical);
  const SectionResult section = ComputeSection(options);
  for (const SectionOrbit& orbit : section.orbits) {
    ASSERT_TRUE(orbit.on_surface);
    EXPECT_EQ(orbit.orbit.initial_state, *on_leaf(orbit.sample, 0.3)) << orbit.sample;
  }
}

TEST(Section, KovalevskayaCrossingsLieOnTheLevelCurveOfItsIntegral) {
  // The Kovalevskaya integral k is conserved along every orbit of the top,
  // so each orbit's crossings lie on one curve k = k(0) of the section: k at
  // every crossing equals k at t = 0 to the integrator's error: lie_poisson4
  // at dt = 0.01 over T = 200 keeps k to < 2e-9 of its size (measured on
  // these orbits); 1e-7 leaves a factor 50 and is still 5 orders below the
  // spread of k between the orbits (checked last).
  SectionOptions options = Small({{2, 2, 1}, {1, 0, 0}});
  options.area = 0.0;
  options.orbit.indicators.time = 200;
  const SectionResult section = ComputeSection(options);
  std::vector<double> levels;
  for (const SectionOrbit& orbit : section.orbits) {
    ASSERT_GT(orbit.crossings.size(), 10u);
    const double k0 =
        EvaluateInvariant(Invariant::kKovalevskaya, options.body, orbit.orbit.initial_state);
    for (const SectionCrossing& c : orbit.crossings) {
      EXPECT_NEAR(EvaluateInvariant(Invariant::kKovalevskaya, options.body, c.x), k0,
                  1e-7 * std::abs(k0));
      // The area, a Casimir, is kept by the Lie–Poisson splitting up to the
      // round-off of 2·10⁴ steps (~1e-12 here): 1e-9.
      EXPECT_NEAR(options.body.inertia.cwiseProduct(c.x.head<3>()).dot(c.x.tail<3>()), 0, 1e-9);
    }
    levels.push_back(k0);
  }
  std::sort(levels.begin(), levels.end());
  EXPECT_GT(levels.back() - levels.front(), 1e-2 * std::abs(levels.back()));
}

// The state of the leaf ⟨IΩ, Γ⟩ = 0 and energy h on the section Γ₃ = 0,
// crossing upwards, at (φ, M₃): Γ = (cos φ, sin φ, 0), and with M = IΩ,
// (M₁, M₂) = τ(−sin φ, cos φ) (⊥ Γ: area 0) with ½(M₁²/I₁ + M₂²/I₂) the
// kinetic energy left; of the two signs of τ the one with dΓ₃/dt > 0.
State OnSection(const Body& body, double h, double phi, double m3) {
  const Vec3& I = body.inertia;
  const double c = std::cos(phi), s = std::sin(phi);
  const Vec3 gamma(c, s, 0);
  const double kinetic = h + body.mu.dot(gamma) - 0.5 * m3 * m3 / I[2];
  const double tau = std::sqrt(kinetic / (0.5 * (s * s / I[0] + c * c / I[1])));
  for (double sign : {1.0, -1.0}) {
    const State x =
        MakeState(Vec3(-sign * tau * s / I[0], sign * tau * c / I[1], m3 / I[2]), gamma);
    State dx;
    EulerPoissonRhs(body, x.data(), dx.data());
    if (dx[5] > 0) return x;
  }
  ADD_FAILURE() << "no upward crossing at phi " << phi << ", M3 " << m3;
  return State::Zero();
}

// The section map: the next upward crossing of Γ₃ = 0 (rkf78, tolerances
// 1e-13), in the coordinates (x, y) of the figure.
std::pair<double, double> NextCrossing(const Body& body, const State& x0, const char* x,
                                       const char* y) {
  IntegratorOptions options;
  options.name = "rkf78";
  options.rtol = 1e-13;
  options.atol = 1e-13;
  std::string error;
  const auto integrator = MakeIntegrator(options, &error);
  SectionRecorder recorder(body, SectionPlane());
  recorder.Start(x0);
  const StepObserver observer = recorder.Observer();
  Orbit orbit(x0);
  // The start is on the plane: a "crossing" at t ≈ 0 is the start itself.
  while (recorder.crossings().empty() || recorder.crossings().back().t < 1e-6) {
    integrator->Advance(body, orbit, 1.0, &observer);
    if (orbit.t > 1000) break;
  }
  const State& c = recorder.crossings().back().x;
  return {FindSectionCoordinate(x)->value(body, c), FindSectionCoordinate(y)->value(body, c)};
}

TEST(Section, MapPreservesAreaInPhiAndM3) {
  // The figure's default coordinates are canonical on Γ₃ = 0: the section
  // map of one leaf has Jacobian determinant 1 in (φ, M₃). A triangle of
  // side ε = 1e-5 around a point keeps its area up to the map's curvature
  // times ε (measured: 1.2e-4 at worst at these points) and the integration
  // error over ε (1e-13/1e-5): within 1e-3. The same map in (Γ₁, M₃) scales
  // areas by |sin φ'/sin φ| (measured: 2.6, 0.076 and 0.31 here), off 1 by
  // far more than 5 %: the test tells canonical coordinates from others.
  const Body body{{1, 1.6, 2.3}, {0.3, 0.2, 0.9}};  // generic: no symmetry helps
  const double h = 0.5, eps = 1e-5;
  const std::pair<double, double> starts[] = {{0.3, 0.2}, {-2.0, 0.0}, {2.2, -0.5}};
  for (const auto& [phi, m3] : starts) {
    const std::pair<double, double> corners[3] = {{phi, m3}, {phi + eps, m3}, {phi, m3 + eps}};
    std::pair<double, double> image[3], other[3];
    for (int k = 0; k < 3; ++k) {
      const State x = OnSection(body, h, corners[k].first, corners[k].second);
      image[k] = NextCrossing(body, x, "phi", "m_3");
      other[k] = NextCrossing(body, x, "gamma_1", "m_3");
    }
    auto area = [](const std::pair<double, double>* p) {
      const double ax = std::remainder(p[1].first - p[0].first, 2 * M_PI);
      const double bx = std::remainder(p[2].first - p[0].first, 2 * M_PI);
      return std::abs(ax * (p[2].second - p[0].second) - bx * (p[1].second - p[0].second));
    };
    EXPECT_NEAR(area(image) / (eps * eps), 1.0, 1e-3) << phi << ", " << m3;
    // In (Γ₁, M₃) the start triangle has area |sin φ| ε².
    const double ratio = area(other) / (std::abs(std::sin(phi)) * eps * eps);
    EXPECT_GT(std::abs(ratio - 1.0), 0.05) << phi << ", " << m3;
  }
}

TEST(SectionNetcdf, IsWrittenWholeWithEveryCrossingAndNothingElse) {
  const SectionResult section = ComputeSection(Small({{2, 2, 1}, {1, 0, 0}}));
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("section_nc_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "s.nc").string();
  WriteSectionNetcdf(path, section, {{"source", "test"}});
  // Only the file: the temporary was renamed onto it.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
  int ncid = -1, dim = -1, var = -1;
  ASSERT_EQ(nc_open(path.c_str(), NC_NOWRITE, &ncid), NC_NOERR);
  std::size_t crossings = 0, orbits = 0;
  ASSERT_EQ(nc_inq_dimid(ncid, "crossing", &dim), NC_NOERR);
  nc_inq_dimlen(ncid, dim, &crossings);
  ASSERT_EQ(nc_inq_dimid(ncid, "orbit", &dim), NC_NOERR);
  nc_inq_dimlen(ncid, dim, &orbits);
  EXPECT_EQ(crossings, static_cast<std::size_t>(section.CrossingCount()));
  EXPECT_EQ(orbits, 3u);
  std::vector<double> t(crossings);
  ASSERT_EQ(nc_inq_varid(ncid, "t", &var), NC_NOERR);
  nc_get_var_double(ncid, var, t.data());
  EXPECT_EQ(t.back(), section.orbits.back().crossings.back().t);
  double mle[3];
  ASSERT_EQ(nc_inq_varid(ncid, "mle", &var), NC_NOERR);
  nc_get_var_double(ncid, var, mle);
  EXPECT_EQ(mle[1], section.orbits[1].orbit.indicators.mle);
  nc_close(ncid);
  // A directory that does not exist: one error naming the file, no file.
  const std::string bad = (dir / "missing" / "s.nc").string();
  try {
    WriteSectionNetcdf(bad, section);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
  std::filesystem::remove_all(dir);
}

TEST(SectionOptions, RejectsBadValues) {
  SectionOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options.energy = -2;  // below −|μ| = −1: no state has H = h
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("energy"), std::string::npos) << error;
  options = SectionOptions();
  options.samples = 0;
  EXPECT_FALSE(options.IsValid(&error));
  options = SectionOptions();
  options.plane.normal.setZero();
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("normal"), std::string::npos) << error;
  options = SectionOptions();
  options.area = NAN;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("area"), std::string::npos) << error;
}

}  // namespace
}  // namespace atlas
