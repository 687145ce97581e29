// The integrator study: which method and step the atlas should integrate
// with (docs/integrator-study.md has the results and the verdicts; this
// program prints its tables).
//
// 1. Orbits. For a few bodies (a chaotic one, a Lagrange top, a body of
//    small ratios, the default atlas's corner cell) and energies h, one
//    orbit each, drawn by the sweep's own sampler (DrawSample, sample 0 of
//    the corner cell's stream) on the surface H = h, is integrated over
//    T_orbit by every method at a range of dt (fixed-step) or rtol
//    (adaptive; atol = rtol · 1e-2). Printed: the steps, the CPU seconds
//    (the median of --repeats timed runs of the trajectory alone, on one
//    thread's CPU clock) and the largest errors of the energy H, of the
//    Casimir |Γ|² − 1 and of the area ⟨IΩ, Γ⟩ over the orbit.
// 2. Labels. The sweep's cells of a subgrid (--subgrid NX×NY per panel,
//    evenly spaced, corners included) of a config, each evaluated by the
//    sweep's own CellEvaluator at every candidate (integrator, dt or rtol),
//    its other layers off. Every sample is labelled as the sweep labels it:
//    chaotic where its MLE exceeds indicators.chaos_threshold, regular
//    otherwise, failed where it is not ok. Against the reference's label, a
//    candidate and the baseline (the config's current choice) are each right
//    or wrong on every sample; McNemar's exact test counts the discordant
//    pairs (b: the baseline right, the candidate wrong; c: the reverse) and
//    gives the two-sided binomial p of min(b, c) in b + c trials at ½. A
//    candidate is worse than the baseline where b > c and p < α.
// 3. Regular cells. Of the cells whose reference chaotic_fraction is 0
//    (every sample ok and regular), how many have a candidate mle_mean
//    within 1e-3 of the reference's.
//
// The choice printed at the end: the cheapest candidate (median CPU seconds
// of the subgrid) that the test does not find worse than the baseline.
//
//   build/bin/integrator_study --part orbits --threads 2
//   build/bin/integrator_study --part sweep --threads 2                 # data/default.toml
//   build/bin/integrator_study --part sweep --threads 2 --config data/publication.toml
//       --subgrid 8x6                                                   # (one line)
#include <omp.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/integrator.h"
#include "core/invariants.h"
#include "core/model.h"
#include "sweep/config/cell_setup.h"
#include "sweep/config/config.h"
#include "sweep/evaluation/cell.h"

namespace atlas {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// An integrator and its one parameter: dt of a fixed-step method, rtol of an
// adaptive one. Written "name:value".
struct Candidate {
  std::string name;
  double value = 0;
  bool adaptive = false;

  std::string Label() const {
    char text[64];
    std::snprintf(text, sizeof text, "%s %s %g", name.c_str(), adaptive ? "rtol" : "dt", value);
    return text;
  }
  bool operator==(const Candidate& o) const { return name == o.name && value == o.value; }
  // The sweep config's overrides of this candidate.
  std::vector<std::string> Overrides() const {
    std::vector<std::string> sets{"integration.integrator=\"" + name + "\""};
    char text[64];
    if (adaptive) {
      std::snprintf(text, sizeof text, "integration.rtol=%.17g", value);
      sets.push_back(text);
      std::snprintf(text, sizeof text, "integration.atol=%.17g", value * 1e-2);
      sets.push_back(text);
    } else {
      std::snprintf(text, sizeof text, "integration.dt=%.17g", value);
      sets.push_back(text);
    }
    return sets;
  }
  IntegratorOptions Options() const {
    IntegratorOptions options;
    options.name = name;
    if (adaptive) {
      options.rtol = value;
      options.atol = value * 1e-2;
    } else {
      options.dt = value;
    }
    return options;
  }
};

bool ParseCandidate(const std::string& text, Candidate* out, std::string* error) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos) {
    *error = "\"" + text + "\" is not name:value";
    return false;
  }
  out->name = text.substr(0, colon);
  const IntegratorInfo* info = FindIntegrator(out->name);
  if (info == nullptr) {
    *error = "unknown integrator \"" + out->name + "\"";
    return false;
  }
  out->adaptive = info->adaptive;
  const std::string value = text.substr(colon + 1);
  std::size_t used = 0;
  try {
    out->value = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size()) {
    *error = "\"" + text + "\": the value is not a number";
    return false;
  }
  if (!(out->value > 0) || !std::isfinite(out->value)) {
    *error = "\"" + text + "\": the value must be positive";
    return false;
  }
  return true;
}

bool ParseCandidates(const std::string& text, std::vector<Candidate>* out, std::string* error) {
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    if (item.empty()) continue;
    Candidate c;
    if (!ParseCandidate(item, &c, error)) return false;
    out->push_back(c);
  }
  return true;
}

double ThreadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double ProcessSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double Median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// McNemar's exact test: the two-sided p of b discordant pairs one way and c
// the other, P(X ≤ min(b, c)) doubled (at most 1) for X ~ Binomial(b + c, ½).
double McNemarExactP(long b, long c) {
  const long n = b + c, k = std::min(b, c);
  if (n == 0) return 1.0;
  double tail = 0;
  for (long m = 0; m <= k; ++m) {
    tail += std::exp(std::lgamma(n + 1.0) - std::lgamma(m + 1.0) - std::lgamma(n - m + 1.0) -
                     static_cast<double>(n) * std::log(2.0));
  }
  return std::min(1.0, 2 * tail);
}

// ---- 1. Orbits --------------------------------------------------------------

struct StudyBody {
  std::string name;
  Body body;
};

struct OrbitRow {
  Candidate candidate;
  long steps = 0;
  double seconds = kNaN;
  double energy = kNaN, casimir = kNaN, area = kNaN;  // the largest errors
};

OrbitRow MeasureOrbit(const Body& body, const State& x0, const Candidate& candidate, double time,
                      int repeats) {
  OrbitRow row;
  row.candidate = candidate;
  std::string error;
  std::unique_ptr<Integrator> integrator = MakeIntegrator(candidate.Options(), &error);
  if (!integrator) {
    std::fprintf(stderr, "integrator_study: error: %s\n", error.c_str());
    std::exit(1);
  }
  const double h0 = EvaluateInvariant(Invariant::kEnergy, body, x0);
  const double c0 = EvaluateInvariant(Invariant::kCasimir, body, x0);
  const double a0 = EvaluateInvariant(Invariant::kArea, body, x0);
  double de = 0, dc = 0, da = 0;
  long steps = 0;
  bool finite = true;
  const StepObserver observer = [&](const Orbit& orbit, double) {
    ++steps;
    const double e = std::fabs(EvaluateInvariant(Invariant::kEnergy, body, orbit.x) - h0);
    const double c = std::fabs(EvaluateInvariant(Invariant::kCasimir, body, orbit.x) - c0);
    const double a = std::fabs(EvaluateInvariant(Invariant::kArea, body, orbit.x) - a0);
    if (!std::isfinite(e + c + a)) finite = false;
    de = std::fmax(de, e);
    dc = std::fmax(dc, c);
    da = std::fmax(da, a);
  };
  {
    Orbit orbit(x0);
    integrator->Reset();
    integrator->Advance(body, orbit, time, &observer);
  }
  row.steps = steps;
  if (finite) {
    row.energy = de;
    row.casimir = dc;
    row.area = da;
  }
  std::vector<double> seconds;
  for (int r = 0; r < repeats; ++r) {
    Orbit orbit(x0);
    integrator->Reset();
    const double start = ThreadSeconds();
    integrator->Advance(body, orbit, time);
    seconds.push_back(ThreadSeconds() - start);
    if (!orbit.x.allFinite()) break;
  }
  row.seconds = Median(seconds);
  return row;
}

void PrintOrbitPart(const SweepConfig& base, const std::vector<Candidate>& candidates,
                    const std::vector<double>& energies, double time, int repeats, int threads,
                    const Candidate& cost_unit) {
  std::vector<StudyBody> bodies = {
      {"chaotic body: I = (1, 1.7, 0.6), μ = (0.3, −0.2, 0.9)", {{1, 1.7, 0.6}, {0.3, -0.2, 0.9}}},
      {"Lagrange top: I = (1, 1, 0.6), μ = (0, 0, 1)", {{1, 1, 0.6}, {0, 0, 1}}},
      {"small ratios: I = (1, 0.12, 0.08), μ = (1, 0, 0)", {{1, 0.12, 0.08}, {1, 0, 0}}},
  };
  {
    // The default atlas's corner: cell (0, 0) of its μ = e3 panel.
    const CellKey corner{.panel = static_cast<int>(base.mu.size()) - 1, .i = 0, .j = 0};
    const Body body = CellBody(base, corner);
    char name[160];
    std::snprintf(name, sizeof name, "atlas corner: I = (1, %g, %g), μ = (%g, %g, %g)",
                  body.inertia[1], body.inertia[2], body.mu[0], body.mu[1], body.mu[2]);
    bodies.push_back({name, body});
  }
  std::printf("## 1. One orbit per body and energy, T = %g\n\n", time);
  std::printf(
      "Trajectory only (no tangent vector), scalar integrators. CPU: the median of %d timed "
      "runs on one thread's clock; × is the CPU relative to %s on the same orbit. Errors: the "
      "largest |H − h|, ||Γ|² − 1| and |⟨IΩ,Γ⟩ − ⟨IΩ,Γ⟩₀| over every step. Adaptive methods: "
      "atol = rtol · 1e-2; steps are accepted steps.\n\n",
      repeats, cost_unit.Label().c_str());
  struct Job {
    int body, energy;
    State x0;
    std::vector<OrbitRow> rows;
  };
  std::vector<Job> jobs;
  for (int b = 0; b < static_cast<int>(bodies.size()); ++b) {
    for (int e = 0; e < static_cast<int>(energies.size()); ++e) {
      SweepConfig config = base;
      config.energy = {energies[e]};
      config.energy_relative = false;
      const std::optional<State> x0 = DrawSample(config, bodies[b].body, {}, 0);
      if (!x0) {
        std::fprintf(stderr, "integrator_study: error: no state with H = %g on %s\n", energies[e],
                     bodies[b].name.c_str());
        std::exit(1);
      }
      jobs.push_back({b, e, *x0, std::vector<OrbitRow>(candidates.size())});
    }
  }
  const int tasks = static_cast<int>(jobs.size() * candidates.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int t = 0; t < tasks; ++t) {
    Job& job = jobs[t / candidates.size()];
    const int c = t % static_cast<int>(candidates.size());
    job.rows[c] = MeasureOrbit(bodies[job.body].body, job.x0, candidates[c], time, repeats);
  }
  for (const Job& job : jobs) {
    const double h = energies[job.energy];
    std::printf("### %s; h = %g\n\n", bodies[job.body].name.c_str(), h);
    std::printf("x₀: Ω = (%.4f, %.4f, %.4f), Γ = (%.4f, %.4f, %.4f)\n\n", job.x0[0], job.x0[1],
                job.x0[2], job.x0[3], job.x0[4], job.x0[5]);
    double unit = kNaN;
    for (const OrbitRow& r : job.rows) {
      if (r.candidate == cost_unit) unit = r.seconds;
    }
    std::printf(
        "| method | dt / rtol | steps | CPU s | × | max energy error | max Casimir error "
        "| max area error |\n|---|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const OrbitRow& r : job.rows) {
      std::printf("| %s | %g | %ld | %.3f | %.2f | %.2e | %.2e | %.2e |\n",
                  r.candidate.name.c_str(), r.candidate.value, r.steps, r.seconds, r.seconds / unit,
                  r.energy, r.casimir, r.area);
    }
    std::printf("\n");
  }
}

// ---- 2. and 3. The sweep's labels -------------------------------------------

struct SweepRun {
  Candidate candidate;
  double seconds = kNaN;           // median CPU seconds of the subgrid, every thread
  std::vector<int> label;          // per sample: 0 regular, 1 chaotic, -1 failed
  std::vector<double> mle;         // per sample: sample_mle (NaN where not ok)
  std::vector<double> fraction;    // per cell: chaotic_fraction
  std::vector<double> mle_mean;    // per cell
  std::vector<int> cell_complete;  // per cell: every sample ok
};

// The config of a candidate: the sweep's, with the candidate's integration
// and only the layer it integrates (the analytic and balance layers cost the
// same at every candidate and integrate nothing of it).
SweepConfig CandidateConfig(const std::string& config_path,
                            const std::vector<std::string>& overrides, const Candidate& candidate) {
  std::vector<std::string> sets = overrides;
  for (const std::string& s : candidate.Overrides()) sets.push_back(s);
  sets.push_back("layers.analytic=false");
  sets.push_back("layers.balance=false");
  SweepConfig config;
  std::string error, source;
  if (!LoadSweepConfigFile(config_path, sets, &config, &source, &error)) {
    std::fprintf(stderr, "integrator_study: error: %s\n", error.c_str());
    std::exit(1);
  }
  return config;
}

// Evaluates the cells (the results into `keep`, if given); returns the CPU
// seconds of every thread.
double EvaluateSubgrid(const SweepConfig& config, const std::vector<CellKey>& cells, int threads,
                       std::vector<CellResult>* keep) {
  const int n = static_cast<int>(cells.size());
  if (keep != nullptr) keep->assign(cells.size(), CellResult(0, ResultColumnsOf(config)));
  const double start = ProcessSeconds();
#pragma omp parallel num_threads(threads)
  {
    CellEvaluator evaluator(config);
#pragma omp for schedule(dynamic, 1)
    for (int k = 0; k < n; ++k) {
      CellResult cell = evaluator.Evaluate(cells[k]);
      if (keep != nullptr) (*keep)[k] = std::move(cell);
    }
  }
  return ProcessSeconds() - start;
}

SweepRun Summarize(const SweepConfig& config, const Candidate& candidate,
                   const std::vector<CellResult>& results) {
  SweepRun run;
  run.candidate = candidate;
  const int ok = CategoryCode(Col("sample_status"), "ok");
  for (const CellResult& cell : results) {
    bool complete = true;
    for (int s = 0; s < cell.samples(); ++s) {
      if (cell.GetSample(Col("sample_status"), s) != ok) {
        run.label.push_back(-1);
        run.mle.push_back(kNaN);
        complete = false;
      } else {
        run.mle.push_back(cell.GetSample(Col("sample_mle"), s));
        run.label.push_back(cell.GetSample(Col("sample_mle"), s) > config.chaos_threshold ? 1 : 0);
      }
    }
    run.fraction.push_back(cell.Get(Col("chaotic_fraction")));
    run.mle_mean.push_back(cell.Get(Col("mle_mean")));
    run.cell_complete.push_back(complete ? 1 : 0);
  }
  return run;
}

// A fixed step must divide the indicators' event intervals: the engine puts
// an event every round(interval/h) steps (core/indicators/lyapunov.h), so a
// step that does not divide them moves the events (dt = 0.08 samples the RQA
// every 0.24, not 0.2: fewer samples, another layer, a cheaper matrix).
bool DividesEvents(const SweepConfig& config, const Candidate& candidate, std::string* error) {
  if (candidate.adaptive) return true;
  const double h = FixedSchedule::Over(config.time, candidate.value).h;
  const std::pair<const char*, double> events[] = {
      {"indicators.rqa_sample_interval", config.rqa_sample_interval},
      {"indicators.renormalization_interval", config.renormalization_interval}};
  for (const auto& [key, interval] : events) {
    const double every = static_cast<double>(std::max(1L, std::lround(interval / h))) * h;
    if (std::fabs(every - interval) > 1e-9 * interval) {
      char text[256];
      std::snprintf(text, sizeof text,
                    "%s: the step %.6g does not divide %s = %g (events would fall every %.6g)",
                    candidate.Label().c_str(), h, key, interval, every);
      *error = text;
      return false;
    }
  }
  return true;
}

std::vector<int> Spaced(int count, int n) {
  std::vector<int> index;
  for (int k = 0; k < count; ++k) {
    const int v = count == 1 ? 0 : static_cast<int>(std::lround(k * (n - 1.0) / (count - 1.0)));
    if (index.empty() || index.back() != v) index.push_back(v);
  }
  return index;
}

int PrintSweepPart(const std::string& config_path, const std::vector<std::string>& overrides,
                   std::optional<Candidate> baseline, const Candidate& reference,
                   std::vector<Candidate> candidates, int sub_x, int sub_y, double alpha,
                   double mle_tolerance, int repeats, int threads) {
  SweepConfig config;
  std::string error;
  std::string source;
  if (!LoadSweepConfigFile(config_path, overrides, &config, &source, &error)) {
    std::fprintf(stderr, "integrator_study: error: %s\n", error.c_str());
    return 1;
  }
  if (!baseline) {
    Candidate current;
    current.name = config.integrator;
    current.adaptive = FindIntegrator(config.integrator)->adaptive;
    current.value = current.adaptive ? config.rtol : config.dt;
    baseline = current;
  }
  if (std::find(candidates.begin(), candidates.end(), *baseline) == candidates.end()) {
    candidates.insert(candidates.begin(), *baseline);
  }
  for (const Candidate& c : candidates) {
    if (!DividesEvents(config, c, &error) || !DividesEvents(config, reference, &error)) {
      std::fprintf(stderr, "integrator_study: error: %s\n", error.c_str());
      return 1;
    }
  }
  std::vector<CellKey> cells;
  for (int panel = 0; panel < static_cast<int>(config.mu.size()); ++panel) {
    for (int j : Spaced(sub_y, config.ny)) {
      for (int i : Spaced(sub_x, config.nx)) cells.push_back({.panel = panel, .i = i, .j = j});
    }
  }
  std::printf("## 2. The sweep's labels: %s\n\n",
              config_path.empty() ? "the default config" : config_path.c_str());
  std::printf(
      "Config: grid %d × %d, %zu panels, h = %g, %d samples per cell, seed %llu, T = %g, "
      "chaos_threshold %g; its integration: %s. Subgrid: %zu cells (%d × %d per panel, evenly "
      "spaced, corners included), %zu samples. Reference: %s. CPU: the median of %d runs of the "
      "subgrid's ensembles (the analytic and balance layers off; every candidate once a round), "
      "every thread's CPU seconds; × relative to the baseline %s.\n\n",
      config.nx, config.ny, config.mu.size(), config.energy[0], config.samples,
      static_cast<unsigned long long>(config.seed), config.time, config.chaos_threshold,
      baseline->Label().c_str(), cells.size(), sub_x, sub_y, cells.size() * config.samples,
      reference.Label().c_str(), repeats, baseline->Label().c_str());
  std::vector<CellResult> results;
  const SweepConfig ref_config = CandidateConfig(config_path, overrides, reference);
  const double ref_seconds = EvaluateSubgrid(ref_config, cells, threads, &results);
  SweepRun ref = Summarize(ref_config, reference, results);
  ref.seconds = ref_seconds;
  std::fprintf(stderr, "integrator_study: reference %s: %.1f CPU s\n", reference.Label().c_str(),
               ref.seconds);
  // The timed runs in rounds, every candidate once a round, so that a slow
  // spell of a shared machine falls on all of them alike.
  std::vector<SweepRun> runs;
  std::vector<std::vector<double>> seconds(candidates.size());
  for (int r = 0; r < repeats; ++r) {
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      const SweepConfig config = CandidateConfig(config_path, overrides, candidates[c]);
      seconds[c].push_back(EvaluateSubgrid(config, cells, threads, r == 0 ? &results : nullptr));
      if (r == 0) runs.push_back(Summarize(config, candidates[c], results));
      std::fprintf(stderr, "integrator_study: round %d: %s: %.1f CPU s\n", r + 1,
                   candidates[c].Label().c_str(), seconds[c].back());
    }
  }
  for (std::size_t c = 0; c < candidates.size(); ++c) runs[c].seconds = Median(seconds[c]);
  const auto base_it = std::find_if(runs.begin(), runs.end(),
                                    [&](const SweepRun& r) { return r.candidate == *baseline; });
  const SweepRun& base = *base_it;
  long ref_chaotic = 0, ref_failed = 0;
  for (int l : ref.label) {
    ref_chaotic += l == 1;
    ref_failed += l == -1;
  }
  std::vector<int> regular_cells;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (ref.cell_complete[k] && ref.fraction[k] == 0) regular_cells.push_back(static_cast<int>(k));
  }
  std::printf(
      "The reference labels %ld of %zu samples chaotic (%ld failed); reference CPU %.1f s. "
      "%zu cells are regular in the reference (every sample ok and regular), %ld samples.\n\n",
      ref_chaotic, ref.label.size(), ref_failed, ref.seconds, regular_cells.size(),
      static_cast<long>(ref.label.size()) - ref_chaotic - ref_failed);
  std::printf(
      "| candidate | CPU s | × | samples unlike the reference | b | c | McNemar p | vs the "
      "baseline | cells with the reference's chaotic_fraction | regular cells' mle_mean "
      "within %g | largest \\|Δ mle_mean\\| of a regular cell | regular samples' MLE within %g | "
      "largest \\|Δ MLE\\| of a regular sample |\n"
      "|---|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|\n",
      mle_tolerance, mle_tolerance);
  const SweepRun* choice = nullptr;
  std::vector<const SweepRun*> order;
  for (const SweepRun& r : runs) order.push_back(&r);
  std::sort(order.begin(), order.end(),
            [](const SweepRun* a, const SweepRun* b) { return a->seconds < b->seconds; });
  for (const SweepRun* r : order) {
    long unlike = 0, b = 0, c = 0;
    for (std::size_t s = 0; s < ref.label.size(); ++s) {
      const bool right = r->label[s] == ref.label[s];
      const bool base_right = base.label[s] == ref.label[s];
      unlike += !right;
      b += base_right && !right;
      c += !base_right && right;
    }
    const double p = McNemarExactP(b, c);
    const bool worse = b > c && p < alpha;
    const char* verdict = r == &base           ? "(baseline)"
                          : worse              ? "**worse**"
                          : c > b && p < alpha ? "better"
                                               : "not found worse";
    int same_fraction = 0;
    for (std::size_t k = 0; k < cells.size(); ++k) {
      const bool both_nan = std::isnan(r->fraction[k]) && std::isnan(ref.fraction[k]);
      same_fraction += both_nan || r->fraction[k] == ref.fraction[k];
    }
    int within = 0;
    double largest = 0;
    for (int k : regular_cells) {
      const double d = std::fabs(r->mle_mean[k] - ref.mle_mean[k]);
      within += d <= mle_tolerance;
      largest = std::isnan(d) ? d : std::fmax(largest, d);
    }
    // The samples regular in the reference: the same MLE, sample by sample.
    long regular_samples = 0, samples_within = 0;
    double largest_sample = 0;
    for (std::size_t s = 0; s < ref.label.size(); ++s) {
      if (ref.label[s] != 0) continue;
      ++regular_samples;
      const double d = std::fabs(r->mle[s] - ref.mle[s]);
      samples_within += d <= mle_tolerance;
      largest_sample = std::isnan(d) ? d : std::fmax(largest_sample, d);
    }
    std::printf(
        "| %s | %.1f | %.2f | %ld | %ld | %ld | %.3g | %s | %d / %zu | %d / %zu | %.1e | %ld / %ld "
        "| %.1e |\n",
        r->candidate.Label().c_str(), r->seconds, r->seconds / base.seconds, unlike, b, c, p,
        verdict, same_fraction, cells.size(), within, regular_cells.size(), largest, samples_within,
        regular_samples, largest_sample);
    if (choice == nullptr && !worse) choice = r;
  }
  std::printf(
      "\nThe cheapest candidate that McNemar's test (α = %g) does not find worse than the "
      "baseline %s: **%s** (%.2f× its CPU).\n\n",
      alpha, baseline->Label().c_str(), choice->candidate.Label().c_str(),
      choice->seconds / base.seconds);
  return 0;
}

int Run(int argc, char** argv) {
  std::string part = "all";
  std::string config_path;
  std::vector<std::string> overrides;
  std::string orbit_methods =
      "lie_poisson2:0.005,lie_poisson2:0.01,lie_poisson2:0.02,"
      "lie_poisson4:0.005,lie_poisson4:0.01,lie_poisson4:0.02,lie_poisson4:0.025,"
      "lie_poisson4:0.04,lie_poisson6:0.02,lie_poisson6:0.04,lie_poisson6:0.05,"
      "lie_poisson6:0.0666666666666667,lie_poisson6:0.1,"
      "rk4:0.005,rk4:0.01,rk4:0.02,"
      "dopri5:1e-8,dopri5:1e-10,dopri5:1e-12,rkf78:1e-10,rkf78:1e-12";
  std::string sweep_methods =
      "lie_poisson2:0.02,lie_poisson2:0.01,lie_poisson4:0.05,lie_poisson4:0.04,"
      "lie_poisson4:0.025,lie_poisson4:0.02,lie_poisson4:0.01,lie_poisson6:0.1,"
      "lie_poisson6:0.0666666666666667,lie_poisson6:0.05,lie_poisson6:0.04,lie_poisson6:0.02,"
      "rk4:0.02,rk4:0.01,dopri5:1e-8,rkf78:1e-10";
  std::string baseline_text, reference_text = "lie_poisson4:0.005";
  std::vector<double> energies = {0.5, 1.5, 5};
  std::string subgrid = "12x6";
  double orbit_time = 5000, alpha = 0.05, mle_tolerance = 1e-3;
  int repeats = 3, threads = 1;
  CLI::App app("Integrator study: energy and Casimir errors against cost, and the sweep's labels");
  app.add_option("--part", part, "orbits, sweep or all")
      ->check(CLI::IsMember({"orbits", "sweep", "all"}));
  app.add_option("--config", config_path, "the sweep's config (default: the embedded default)");
  app.add_option("--set", overrides, "sweep config override key=value (repeatable)");
  app.add_option("--orbit-methods", orbit_methods, "part 1: name:dt or name:rtol, comma-separated");
  app.add_option("--methods", sweep_methods, "part 2: the candidates, name:dt or name:rtol");
  app.add_option("--baseline", baseline_text, "part 2: name:value (default: the config's own)");
  app.add_option("--reference", reference_text, "part 2: the fine reference, name:value");
  app.add_option("--energies", energies, "part 1: the energies h, comma-separated")->delimiter(',');
  app.add_option("--orbit-time", orbit_time, "part 1: T of each orbit");
  app.add_option("--subgrid", subgrid, "part 2: NXxNY cells per panel");
  app.add_option("--alpha", alpha, "part 2: the level of McNemar's test");
  app.add_option("--repeats", repeats, "timed runs of each row (the median is printed)");
  app.add_option("--threads", threads, "OpenMP threads");
  CLI11_PARSE(app, argc, argv);

  std::string error;
  std::vector<Candidate> orbit_candidates, sweep_candidates;
  Candidate reference;
  std::optional<Candidate> baseline;
  int sub_x = 0, sub_y = 0;
  bool ok = ParseCandidates(orbit_methods, &orbit_candidates, &error) &&
            ParseCandidates(sweep_methods, &sweep_candidates, &error) &&
            ParseCandidate(reference_text, &reference, &error);
  if (ok && !baseline_text.empty()) {
    Candidate b;
    ok = ParseCandidate(baseline_text, &b, &error);
    baseline = b;
  }
  if (ok &&
      (std::sscanf(subgrid.c_str(), "%dx%d", &sub_x, &sub_y) != 2 || sub_x < 1 || sub_y < 1)) {
    error = "--subgrid \"" + subgrid + "\" is not NXxNY with NX, NY ≥ 1";
    ok = false;
  }
  if (ok && (repeats < 1 || threads < 1 || !(orbit_time > 0))) {
    error = "--repeats and --threads must be ≥ 1 and --orbit-time > 0";
    ok = false;
  }
  if (!ok) {
    std::fprintf(stderr, "integrator_study: error: %s\n", error.c_str());
    return 1;
  }

  std::printf("# Integrator study\n\n");
  if (part != "sweep") {
    SweepConfig base;
    if (!LoadSweepConfig(DefaultConfigText(), "(embedded default)", {}, &base, &error)) {
      std::fprintf(stderr, "integrator_study: error: %s\n", error.c_str());
      return 1;
    }
    Candidate unit;
    ParseCandidate("lie_poisson4:0.02", &unit, &error);
    PrintOrbitPart(base, orbit_candidates, energies, orbit_time, repeats, threads, unit);
  }
  if (part != "orbits") {
    return PrintSweepPart(config_path, overrides, baseline, reference, sweep_candidates, sub_x,
                          sub_y, alpha, mle_tolerance, repeats, threads);
  }
  return 0;
}

}  // namespace
}  // namespace atlas

int main(int argc, char** argv) { return atlas::Run(argc, argv); }
