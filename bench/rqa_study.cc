// The RQA study: which recurrence measure, sampled how, tells the regular
// orbits of the atlas from the chaotic ones (docs/rqa-study.md has the
// results and the reasoning; this program reproduces its tables).
//
// 1. A labelled set. Cells drawn at random from the sweep's grid (the
//    default config unless --set changes it), for every panel's μ, and
//    initial conditions from the sweep's own sampler DrawSample: the very
//    orbits the atlas integrates. Each is labelled by a long run (T_label,
//    lie_poisson4): regular where MEGNO ⟨Y⟩ stays near 2 (quasi-periodic) or
//    below (periodic) at T_label/2 and T_label, chaotic where ⟨Y⟩ has left 2
//    by then and keeps growing (⟨Y⟩ ≈ λt/2), ambiguous otherwise (left out of
//    the scores, counted). The integrable cells (Lagrange and Kovalevskaya
//    in every assignment of the body axes that the plane I = (1, x, y) holds)
//    are labelled the same way as a check: every one must come out regular.
// 2. Candidates. The atlas's orbit (T and dt of the config) sampled every
//    Δs; for every Theiler window w, threshold (target recurrence rate or
//    fixed ε) and minimum line length l_min the measures DET, LAM, L_mean,
//    ENTR, TT, L_max, RR, and of the white vertical lines (recurrence times)
//    their Shannon entropy RTE and mean MRT.
// 3. Scores. The cells are split in two halves by a random bit of each cell
//    (its panel's stream, as the subset):
//    a candidate's orientation and its decision threshold (the one of least
//    balanced error) are chosen on the training half; the table ranks by the
//    training ROC AUC and reports the held-out AUC, Fisher's ratio and the
//    held-out error rates at the training threshold.
//
//   build/bin/rqa_study --threads 2 > study.md          # the default atlas, T = 100
//   build/bin/rqa_study --set integration.time=400 --set integration.dt=0.01
//       --intervals 0.2,0.4,1 --threads 2               # (one line) the publication length
#include <omp.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/counter_rng.h"
#include "core/indicators.h"
#include "core/integrator.h"
#include "core/model.h"
#include "core/rqa.h"
#include "sweep/config/config.h"
#include "sweep/evaluation/cell.h"

namespace atlas {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The integrable cases of a body in any assignment of its axes: two equal
// moments I_a = I_b and μ along the third axis k (Lagrange), or I_a = I_b =
// 2 I_k and μ in the plane of a and b (Kovalevskaya). Relative tolerance 1e-9.
std::string IntegrableCase(const Body& body) {
  auto same = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(a, b); };
  const double mu_scale = std::max(body.mu.norm(), 1e-300);
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    if (!same(body.inertia[a], body.inertia[b])) continue;
    if (std::abs(body.mu[a]) <= 1e-9 * mu_scale && std::abs(body.mu[b]) <= 1e-9 * mu_scale) {
      return "lagrange";
    }
    if (same(body.inertia[a], 2 * body.inertia[k]) && std::abs(body.mu[k]) <= 1e-9 * mu_scale) {
      return "kovalevskaya";
    }
  }
  return "";
}

enum Label { kFailed = -2, kAmbiguous = -1, kRegular = 0, kChaotic = 1 };

struct LabelRule {
  double regular_megno = 2.5;  // ⟨Y⟩ ≤ this at T/2 and T: regular
  double chaotic_half = 4.0;   // ⟨Y⟩(T/2) above this and
  double chaotic_full = 8.0;   // ⟨Y⟩(T) above this: chaotic
};

struct OrbitCase {
  int panel = 0, i = 0, j = 0, sample = 0;
  double x = 0, y = 0;
  std::string integrable;  // "", "lagrange", "kovalevskaya"
  bool held_out = false;
  bool validation_only = false;  // an integrable cell added for the check
  State x0 = State::Zero();
  // The long run.
  double mle_label = kNaN, megno_label = kNaN, mle_half = kNaN, megno_half = kNaN;
  double label_drift = kNaN;
  int label = kFailed;
  // The atlas's own indicators of this orbit (the sweep's engine and options).
  double mle = kNaN, megno = kNaN, fli = kNaN, det = kNaN, lam = kNaN, rte = kNaN;
  std::vector<float> features;
};

struct Threshold {
  bool fixed = false;
  double value = 0;
  std::string Name() const {
    char text[32];
    std::snprintf(text, sizeof text, fixed ? "ε = %g" : "rr = %g", value);
    return text;
  }
};

struct Setting {
  int interval_index = 0;
  double interval = 0;  // Δs
  int window = 1;       // w, samples
  Threshold threshold;
};

// The measures of one matrix, each for every l_min (applied to diagonal,
// vertical and white lines alike), then two that need none.
const char* const kLineMeasures[] = {"det", "lam", "l_mean",   "entr",
                                     "tt",  "rte", "rte_norm", "mrt"};
constexpr int kLineMeasureCount = 8;
const char* const kPlainMeasures[] = {"l_max", "rr"};
constexpr int kPlainMeasureCount = 2;

struct Grid {
  std::vector<double> intervals;
  std::vector<Setting> settings;
  std::vector<int> min_lines;
  int PerSetting() const {
    return kLineMeasureCount * static_cast<int>(min_lines.size()) + kPlainMeasureCount;
  }
  int FeatureCount() const { return PerSetting() * static_cast<int>(settings.size()); }

  struct Feature {
    int setting;
    std::string measure;
    int min_line;  // 0: none
  };
  Feature Describe(int f) const {
    const int s = f / PerSetting(), r = f % PerSetting();
    const int lines = static_cast<int>(min_lines.size());
    if (r < kLineMeasureCount * lines) {
      return {s, kLineMeasures[r / lines], min_lines[r % lines]};
    }
    return {s, kPlainMeasures[r - kLineMeasureCount * lines], 0};
  }
  int Index(int setting, const std::string& measure, int min_line) const {
    for (int f = setting * PerSetting(); f < (setting + 1) * PerSetting(); ++f) {
      const Feature d = Describe(f);
      if (d.measure == measure && (d.min_line == min_line || d.min_line == 0)) return f;
    }
    return -1;
  }
};

// Shannon entropy (nats), the same divided by ln of the longest counted
// white line (Kraemer et al. 2018's normalisation; 0 for fewer than two
// lengths) and the mean of the white lines of length ≥ l_min.
void WhiteLineMeasures(const std::vector<std::int64_t>& white, int min_line, double* entropy,
                       double* normalized, double* mean) {
  std::int64_t lines = 0, points = 0;
  std::size_t longest = 0;
  for (std::size_t t = std::max(min_line, 1); t < white.size(); ++t) {
    lines += white[t];
    points += static_cast<std::int64_t>(t) * white[t];
    if (white[t] != 0) longest = t;
  }
  *entropy = *normalized = *mean = 0;
  if (lines == 0) return;
  *mean = static_cast<double>(points) / static_cast<double>(lines);
  for (std::size_t t = std::max(min_line, 1); t < white.size(); ++t) {
    if (white[t] == 0) continue;
    const double p = static_cast<double>(white[t]) / static_cast<double>(lines);
    *entropy -= p * std::log(p);
  }
  if (longest > 1) *normalized = *entropy / std::log(static_cast<double>(longest));
}

// Fills the features of one setting from the analyzer's last matrix.
void SettingFeatures(const Grid& grid, int setting, const RecurrenceLines& lines, float* out) {
  const int nl = static_cast<int>(grid.min_lines.size());
  RqaResult any;
  for (int k = 0; k < nl; ++k) {
    const int l = grid.min_lines[k];
    const RqaResult r = RqaMeasures(lines, l, l, l);
    double rte = 0, rte_norm = 0, mrt = 0;
    WhiteLineMeasures(lines.white, l, &rte, &rte_norm, &mrt);
    const double values[kLineMeasureCount] = {r.det, r.lam, r.l_mean, r.entr,
                                              r.tt,  rte,   rte_norm, mrt};
    for (int m = 0; m < kLineMeasureCount; ++m) out[m * nl + k] = static_cast<float>(values[m]);
    any = r;
  }
  out[kLineMeasureCount * nl] = static_cast<float>(any.l_max);
  out[kLineMeasureCount * nl + 1] = static_cast<float>(any.rr);
  (void)setting;
}

// ---- Scores -----------------------------------------------------------------

// P(score of a chaotic orbit > score of a regular one), ties counted ½
// (the Mann–Whitney statistic with mid-ranks).
double RocAuc(const std::vector<double>& value, const std::vector<int>& label) {
  std::vector<int> order(value.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return value[a] < value[b]; });
  double rank_sum = 0;
  std::int64_t positives = 0, negatives = 0;
  for (std::size_t k = 0; k < order.size();) {
    std::size_t end = k;
    while (end < order.size() && value[order[end]] == value[order[k]]) ++end;
    const double mid_rank = 0.5 * static_cast<double>(k + 1 + end);  // ranks k+1 … end
    for (std::size_t q = k; q < end; ++q) {
      if (label[order[q]] == kChaotic) rank_sum += mid_rank;
    }
    k = end;
  }
  for (int l : label) (l == kChaotic ? positives : negatives) += 1;
  if (positives == 0 || negatives == 0) return kNaN;
  return (rank_sum - 0.5 * static_cast<double>(positives) * static_cast<double>(positives + 1)) /
         (static_cast<double>(positives) * static_cast<double>(negatives));
}

// Hanley & McNeil's (1982) standard error of an AUC.
double AucStandardError(double auc, std::int64_t positives, std::int64_t negatives) {
  const double q1 = auc / (2 - auc), q2 = 2 * auc * auc / (1 + auc);
  const double p = static_cast<double>(positives), n = static_cast<double>(negatives);
  return std::sqrt((auc * (1 - auc) + (p - 1) * (q1 - auc * auc) + (n - 1) * (q2 - auc * auc)) /
                   (p * n));
}

// (m_c − m_r)² / (s_c² + s_r²).
double FisherRatio(const std::vector<double>& value, const std::vector<int>& label) {
  double sum[2] = {0, 0}, square[2] = {0, 0};
  int count[2] = {0, 0};
  for (std::size_t k = 0; k < value.size(); ++k) {
    sum[label[k]] += value[k];
    square[label[k]] += value[k] * value[k];
    ++count[label[k]];
  }
  if (count[0] < 2 || count[1] < 2) return kNaN;
  double mean[2], var[2];
  for (int c = 0; c < 2; ++c) {
    mean[c] = sum[c] / count[c];
    var[c] = std::max(0.0, square[c] / count[c] - mean[c] * mean[c]);
  }
  const double spread = var[0] + var[1];
  return spread > 0 ? (mean[1] - mean[0]) * (mean[1] - mean[0]) / spread
                    : std::numeric_limits<double>::infinity();
}

struct Rule {
  double sign = 1;  // chaotic where sign · value > cut
  double cut = 0;
};

// The cut of least balanced error (mean of the two classes' error rates).
Rule TrainRule(const std::vector<double>& value, const std::vector<int>& label, double auc) {
  Rule rule;
  rule.sign = auc >= 0.5 ? 1 : -1;
  std::vector<std::pair<double, int>> v;
  int positives = 0, negatives = 0;
  for (std::size_t k = 0; k < value.size(); ++k) {
    v.emplace_back(rule.sign * value[k], label[k]);
    (label[k] == kChaotic ? positives : negatives) += 1;
  }
  std::sort(v.begin(), v.end());
  // Cut below everything: every orbit called chaotic.
  int chaotic_below = 0, regular_below = 0;
  double best = 0.5;
  rule.cut = v.empty() ? 0 : v.front().first - 1;
  for (std::size_t k = 0; k < v.size(); ++k) {
    (v[k].second == kChaotic ? chaotic_below : regular_below) += 1;
    if (k + 1 < v.size() && v[k + 1].first == v[k].first) continue;
    const double error =
        0.5 * (static_cast<double>(chaotic_below) / std::max(positives, 1) +
               static_cast<double>(negatives - regular_below) / std::max(negatives, 1));
    if (error < best) {
      best = error;
      rule.cut = k + 1 < v.size() ? 0.5 * (v[k].first + v[k + 1].first) : v[k].first;
    }
  }
  return rule;
}

struct Errors {
  double plain = 0, balanced = 0;
};

Errors ApplyRule(const Rule& rule, const std::vector<double>& value,
                 const std::vector<int>& label) {
  int wrong = 0, wrong_class[2] = {0, 0}, count[2] = {0, 0};
  for (std::size_t k = 0; k < value.size(); ++k) {
    const int predicted = rule.sign * value[k] > rule.cut ? kChaotic : kRegular;
    ++count[label[k]];
    if (predicted != label[k]) {
      ++wrong;
      ++wrong_class[label[k]];
    }
  }
  Errors e;
  e.plain = value.empty() ? kNaN : static_cast<double>(wrong) / static_cast<double>(value.size());
  e.balanced = 0.5 * (static_cast<double>(wrong_class[0]) / std::max(count[0], 1) +
                      static_cast<double>(wrong_class[1]) / std::max(count[1], 1));
  return e;
}

struct Score {
  double train_auc = kNaN, train_fisher = kNaN, test_auc = kNaN, test_auc_se = kNaN,
         test_fisher = kNaN;
  Errors test;
  Rule rule;                           // chosen on the training half
  double test_mean[2] = {kNaN, kNaN};  // held-out mean and sd, [regular, chaotic]
  double test_sd[2] = {kNaN, kNaN};
};

struct Split {
  std::vector<int> train, test;  // orbit indices with a regular/chaotic label
};

template <typename Value>
Score ScoreOf(const Split& split, const std::vector<OrbitCase>& orbits, Value&& value) {
  auto gather = [&](const std::vector<int>& index, std::vector<double>* v, std::vector<int>* l) {
    for (int k : index) {
      v->push_back(value(orbits[k]));
      l->push_back(orbits[k].label);
    }
  };
  std::vector<double> train_v, test_v;
  std::vector<int> train_l, test_l;
  gather(split.train, &train_v, &train_l);
  gather(split.test, &test_v, &test_l);
  Score s;
  s.train_auc = RocAuc(train_v, train_l);
  s.train_fisher = FisherRatio(train_v, train_l);
  const Rule rule = TrainRule(train_v, train_l, s.train_auc);
  const double auc = RocAuc(test_v, test_l);
  s.test_auc = rule.sign > 0 ? auc : 1 - auc;  // oriented as chosen on the training half
  const std::int64_t chaotic = std::count(test_l.begin(), test_l.end(), kChaotic);
  s.test_auc_se =
      AucStandardError(s.test_auc, chaotic, static_cast<std::int64_t>(test_l.size()) - chaotic);
  s.test_fisher = FisherRatio(test_v, test_l);
  s.test = ApplyRule(rule, test_v, test_l);
  s.rule = rule;
  for (int c = 0; c < 2; ++c) {
    double sum = 0, square = 0;
    int count = 0;
    for (std::size_t k = 0; k < test_v.size(); ++k) {
      if (test_l[k] != c) continue;
      sum += test_v[k];
      square += test_v[k] * test_v[k];
      ++count;
    }
    if (count < 2) continue;
    s.test_mean[c] = sum / count;
    s.test_sd[c] = std::sqrt(std::max(0.0, (square - sum * sum / count) / (count - 1)));
  }
  if (rule.sign < 0) s.train_auc = 1 - s.train_auc;
  return s;
}

std::vector<double> ParseList(const std::string& text) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    if (!item.empty()) values.push_back(std::stod(item));
  }
  return values;
}

// ---- The study --------------------------------------------------------------

struct StudyOptions {
  int cells_per_panel = 110;
  int samples_per_cell = 2;
  double label_time = 5000;
  double label_dt = 0.01;
  std::string intervals = "0.1,0.2,0.5,1";
  std::string windows = "0,0.5,1,2,5,10";  // time units; 0: w = 1
  std::string rates = "0.01,0.02,0.05,0.1,0.2";
  std::string epsilons = "0.05,0.1,0.2,0.4";
  std::string min_lines = "1,2,3,5,10,20,30,50,100";
  int threads = 1;
  int top = 25;
  std::string focus = "rte";
  std::string csv;
  std::vector<std::string> overrides;
  std::uint64_t selection_seed = 2024;
};

std::vector<OrbitCase> ChooseOrbits(const SweepConfig& config, const StudyOptions& options) {
  std::vector<OrbitCase> orbits;
  const int panels = static_cast<int>(config.mu.size());
  for (int panel = 0; panel < panels; ++panel) {
    // A random subset of the cells (a partial Fisher–Yates shuffle), then
    // every integrable cell that the subset missed, for the label check.
    std::vector<int> cells(static_cast<std::size_t>(config.nx) * config.ny);
    std::iota(cells.begin(), cells.end(), 0);
    // The panel's stream (the atlas's generator, core/counter_rng.h) picks
    // the subset, then gives each cell, in the order of its index, the bit
    // that holds it out: both a pure function of (seed, panel, cell).
    SeededStream random(options.selection_seed, StreamPurpose::kRqaStudy,
                        static_cast<std::uint64_t>(panel));
    const int chosen = std::min<int>(options.cells_per_panel, static_cast<int>(cells.size()));
    for (int k = 0; k < chosen; ++k) {
      const int pick =
          k + static_cast<int>(random.NextIndex(static_cast<std::uint32_t>(cells.size() - k)));
      std::swap(cells[k], cells[pick]);
    }
    std::vector<bool> in_subset(cells.size(), false), held_out(cells.size(), false);
    for (int k = 0; k < chosen; ++k) in_subset[cells[k]] = true;
    for (std::size_t cell = 0; cell < cells.size(); ++cell) {
      held_out[cell] = (random.NextWord() & 1) != 0;
    }
    for (int cell = 0; cell < static_cast<int>(cells.size()); ++cell) {
      const int i = cell % config.nx, j = cell / config.nx;
      const Body body = CellBody(config, {.panel = panel, .i = i, .j = j});
      const std::string integrable = IntegrableCase(body);
      if (!in_subset[cell] && integrable.empty()) continue;
      const int samples = in_subset[cell] ? options.samples_per_cell : 1;
      for (int sample = 0; sample < samples; ++sample) {
        const std::optional<State> x0 = DrawSample(config, body, {.i = i, .j = j}, sample);
        if (!x0) continue;
        OrbitCase o;
        o.panel = panel;
        o.i = i;
        o.j = j;
        o.sample = sample;
        o.x = GridX(config, i);
        o.y = GridY(config, j);
        o.integrable = integrable;
        o.validation_only = !in_subset[cell];
        o.held_out = held_out[cell];
        o.x0 = *x0;
        orbits.push_back(o);
      }
    }
  }
  return orbits;
}

int ApplyLabelRule(const OrbitCase& o, const LabelRule& rule) {
  if (!std::isfinite(o.megno_label) || !std::isfinite(o.megno_half)) return kFailed;
  if (o.megno_half <= rule.regular_megno && o.megno_label <= rule.regular_megno) return kRegular;
  if (o.megno_half > rule.chaotic_half && o.megno_label > rule.chaotic_full) return kChaotic;
  return kAmbiguous;
}

// The label run: MLE and MEGNO over T_label, with their values at T_label/2
// from the renormalisation history, and the energy drift.
void Label(const SweepConfig& config, IndicatorEngine& engine, OrbitCase* o) {
  const Body body = CellBody(config, {.panel = o->panel, .i = o->i, .j = o->j});
  double drift = 0;
  bool finite = true;
  const StepObserver observer = [&](const Orbit& orbit, double) {
    const double e = Energy(body, orbit.x.data());
    if (!std::isfinite(e)) finite = false;
    drift = std::fmax(drift, std::fabs(e - config.energy[0]));
  };
  const IndicatorReport r = engine.Run(body, o->x0, &observer);
  o->label_drift = finite ? drift : kNaN;
  if (!r.ok() || !finite || drift > config.blowup_energy_drift) return;
  o->mle_label = r.mle;
  o->megno_label = r.megno;
  const double half = 0.5 * engine.options().time;
  for (const LyapunovSample& s : r.history) {
    if (s.t >= half * (1 - 1e-12)) {
      o->mle_half = s.log_growth / s.t;
      o->megno_half = s.mean_megno;
      break;
    }
  }
}

// The atlas's orbit sampled every base interval (the engine's fixed-step
// schedule: N = ⌈T/dt⌉ steps h = T/N, a sample every round(Δs/h) steps).
Eigen::MatrixXd AtlasSamples(const SweepConfig& config, Integrator& integrator, const Body& body,
                             const State& x0, double base_interval) {
  const long steps = FixedStepCount(config.time, config.dt);
  const double h = config.time / static_cast<double>(steps);
  const long every = std::max(1L, std::lround(base_interval / h));
  Eigen::MatrixXd points(kStateDimension, steps / every + 1);
  Orbit orbit(x0);
  integrator.Reset();
  points.col(0) = orbit.x;
  for (long n = 1; n <= steps; ++n) {
    integrator.Advance(body, orbit, h);
    if (n % every == 0) points.col(n / every) = orbit.x;
  }
  return points;
}

void Measure(const SweepConfig& config, const Grid& grid, Integrator& integrator,
             IndicatorEngine& atlas_engine, RqaAnalyzer& analyzer, OrbitCase* o) {
  const Body body = CellBody(config, {.panel = o->panel, .i = o->i, .j = o->j});
  // The atlas's own numbers for this orbit, exactly as a sweep computes them.
  const IndicatorReport atlas = atlas_engine.Run(body, o->x0);
  if (atlas.ok()) {
    o->mle = atlas.mle;
    o->megno = atlas.megno;
    o->fli = atlas.fli;
    o->det = atlas.rqa.det;
    o->lam = atlas.rqa.lam;
    o->rte = atlas.rqa.rte;
  }
  o->features.assign(grid.FeatureCount(), std::numeric_limits<float>::quiet_NaN());
  const Eigen::MatrixXd base =
      AtlasSamples(config, integrator, body, o->x0, grid.intervals.front());
  if (!base.allFinite()) return;
  for (int s = 0; s < static_cast<int>(grid.settings.size()); ++s) {
    const Setting& setting = grid.settings[s];
    const int stride = static_cast<int>(std::lround(setting.interval / grid.intervals.front()));
    const int n = static_cast<int>((base.cols() - 1) / stride + 1);
    Eigen::MatrixXd points(kStateDimension, n);
    for (int k = 0; k < n; ++k) points.col(k) = base.col(static_cast<Eigen::Index>(k) * stride);
    if (n <= setting.window + 1) continue;
    RqaOptions options;
    options.theiler_window = setting.window;
    if (setting.threshold.fixed) {
      options.threshold = RqaOptions::Threshold::kFixed;
      options.epsilon = setting.threshold.value;
    } else {
      options.recurrence_rate = setting.threshold.value;
    }
    analyzer.Analyze(points, options);
    SettingFeatures(grid, s, analyzer.lines(), o->features.data() + s * grid.PerSetting());
  }
}

std::string Fixed(double v, int digits = 3) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

void PrintScoreHeader() {
  std::printf(
      "| measure | Δs | w (samples / time) | threshold | l_min | AUC train | AUC held-out (±SE) | "
      "Fisher held-out | error held-out | balanced error held-out |\n"
      "|---|---:|---:|---|---:|---:|---:|---:|---:|---:|\n");
}

void PrintScoreRow(const std::string& measure, const std::string& interval,
                   const std::string& window, const std::string& threshold,
                   const std::string& min_line, const Score& s) {
  std::printf("| %s | %s | %s | %s | %s | %s | %s ± %s | %s | %s | %s |\n", measure.c_str(),
              interval.c_str(), window.c_str(), threshold.c_str(), min_line.c_str(),
              Fixed(s.train_auc).c_str(), Fixed(s.test_auc).c_str(), Fixed(s.test_auc_se).c_str(),
              Fixed(s.test_fisher, 2).c_str(), Fixed(s.test.plain).c_str(),
              Fixed(s.test.balanced).c_str());
}

int Run(int argc, char** argv) {
  StudyOptions options;
  CLI::App app("RQA study: which recurrence measure separates regular from chaotic orbits");
  app.add_option("--cells", options.cells_per_panel, "random cells per panel");
  app.add_option("--samples", options.samples_per_cell, "DrawSample samples per chosen cell");
  app.add_option("--label-time", options.label_time, "T of the labelling run");
  app.add_option("--label-dt", options.label_dt, "dt of the labelling run (lie_poisson4)");
  app.add_option("--intervals", options.intervals, "Δs, multiples of the first");
  app.add_option("--windows", options.windows, "Theiler windows in time units (0: w = 1)");
  app.add_option("--rates", options.rates, "target recurrence rates");
  app.add_option("--epsilons", options.epsilons, "fixed thresholds ε");
  app.add_option("--min-lines", options.min_lines, "l_min (and v_min, white l_min)");
  app.add_option("--threads", options.threads, "OpenMP threads");
  app.add_option("--top", options.top, "rows of the ranking");
  app.add_option("--focus", options.focus, "measure whose sensitivity is tabulated");
  app.add_option("--csv", options.csv, "write every orbit's labels and chosen features here");
  app.add_option("--set", options.overrides, "sweep config override key=value (repeatable)");
  CLI11_PARSE(app, argc, argv);

  SweepConfig config;
  std::string error;
  if (!LoadSweepConfig(DefaultConfigText(), "(embedded default)", options.overrides, &config,
                       &error)) {
    std::fprintf(stderr, "rqa_study: error: %s\n", error.c_str());
    return 1;
  }

  Grid grid;
  grid.intervals = ParseList(options.intervals);
  std::sort(grid.intervals.begin(), grid.intervals.end());
  for (double m : ParseList(options.min_lines)) grid.min_lines.push_back(static_cast<int>(m));
  std::vector<Threshold> thresholds;
  for (double r : ParseList(options.rates)) thresholds.push_back({false, r});
  for (double e : ParseList(options.epsilons)) thresholds.push_back({true, e});
  for (int d = 0; d < static_cast<int>(grid.intervals.size()); ++d) {
    const double ds = grid.intervals[d];
    const double ratio = ds / grid.intervals.front();
    if (std::abs(ratio - std::round(ratio)) > 1e-9) {
      std::fprintf(stderr, "rqa_study: error: --intervals: %g is not a multiple of %g\n", ds,
                   grid.intervals.front());
      return 1;
    }
    std::vector<int> windows;
    for (double wt : ParseList(options.windows)) {
      const int w = std::max(1, static_cast<int>(std::lround(wt / ds)));
      if (std::find(windows.begin(), windows.end(), w) == windows.end()) windows.push_back(w);
    }
    for (int w : windows) {
      for (const Threshold& t : thresholds) grid.settings.push_back({d, ds, w, t});
    }
  }

  std::vector<OrbitCase> orbits = ChooseOrbits(config, options);
  std::fprintf(stderr, "rqa_study: %zu orbits, %zu matrix settings, %d features per orbit\n",
               orbits.size(), grid.settings.size(), grid.FeatureCount());

  IndicatorOptions label_options;
  label_options.indicators = IndicatorSet::None().Add(Indicator::kMle).Add(Indicator::kMegno);
  label_options.integrator.name = "lie_poisson4";
  label_options.integrator.dt = options.label_dt;
  label_options.time = options.label_time;
  label_options.renormalization_interval = 1.0;
  label_options.record_history = true;

  const auto start = std::chrono::steady_clock::now();
  int done = 0;
#pragma omp parallel num_threads(options.threads)
  {
    IndicatorEngine label_engine(label_options);
    IndicatorEngine atlas_engine(EnsembleIndicatorOptions(config));
    IntegratorOptions integrator_options;
    integrator_options.name = config.integrator;
    integrator_options.dt = config.dt;
    std::string integrator_error;
    std::unique_ptr<Integrator> integrator = MakeIntegrator(integrator_options, &integrator_error);
    RqaAnalyzer analyzer;
#pragma omp for schedule(dynamic, 1)
    for (int k = 0; k < static_cast<int>(orbits.size()); ++k) {
      Label(config, label_engine, &orbits[k]);
      Measure(config, grid, *integrator, atlas_engine, analyzer, &orbits[k]);
#pragma omp critical
      {
        ++done;
        if (done % 50 == 0) {
          const double seconds =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          std::fprintf(stderr, "rqa_study: %d / %zu orbits, %.0f s\n", done, orbits.size(),
                       seconds);
        }
      }
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const LabelRule rule;
  for (OrbitCase& o : orbits) o.label = ApplyLabelRule(o, rule);

  // ---- Labels ----
  std::printf("# RQA study\n\n");
  std::printf(
      "Config: grid %d × %d, panels %zu, energy %g, seed %llu; atlas orbit T = %g, dt = %g "
      "(%s). Labels: lie_poisson4, T = %g, dt = %g. %zu orbits, %.0f s wall on %d "
      "threads.\n\n",
      config.nx, config.ny, config.mu.size(), config.energy[0],
      static_cast<unsigned long long>(config.seed), config.time, config.dt,
      config.integrator.c_str(), options.label_time, options.label_dt, orbits.size(), seconds,
      options.threads);
  std::printf(
      "Label rule: regular where ⟨Y⟩ ≤ %g at T/2 and T; chaotic where ⟨Y⟩(T/2) > %g and "
      "⟨Y⟩(T) > %g; ambiguous otherwise.\n\n",
      rule.regular_megno, rule.chaotic_half, rule.chaotic_full);
  std::printf(
      "| set | panel | orbits | regular | chaotic | ambiguous | failed |\n"
      "|---|---|---:|---:|---:|---:|---:|\n");
  for (int validation = 0; validation < 2; ++validation) {
    for (int panel = 0; panel < static_cast<int>(config.mu.size()); ++panel) {
      int count[5] = {0, 0, 0, 0, 0};
      for (const OrbitCase& o : orbits) {
        if (o.panel != panel || o.validation_only != (validation == 1)) continue;
        ++count[o.label + 2];
        ++count[4];
      }
      const Vec3& mu = config.mu[panel];
      std::printf("| %s | μ = (%g, %g, %g) | %d | %d | %d | %d | %d |\n",
                  validation ? "integrable cells (check)" : "random cells", mu[0], mu[1], mu[2],
                  count[4], count[2], count[3], count[1], count[0]);
    }
  }
  // The check: every integrable orbit regular, with its MLE and MEGNO.
  int integrable = 0, integrable_regular = 0;
  double worst_megno = 0, worst_mle = 0;
  for (const OrbitCase& o : orbits) {
    if (o.integrable.empty()) continue;
    ++integrable;
    if (o.label == kRegular) ++integrable_regular;
    if (std::isfinite(o.megno_label)) worst_megno = std::max(worst_megno, o.megno_label);
    if (std::isfinite(o.mle_label)) worst_mle = std::max(worst_mle, o.mle_label);
  }
  std::printf(
      "\nIntegrable-case orbits (Lagrange, Kovalevskaya in every axis assignment): %d, "
      "labelled regular %d; largest ⟨Y⟩(T) %.3f, largest MLE(T) %.2e.\n",
      integrable, integrable_regular, worst_megno, worst_mle);
  for (const OrbitCase& o : orbits) {
    if (!o.integrable.empty() && o.label != kRegular) {
      std::printf(
          "- not regular: panel %d cell (%d, %d) x = %g y = %g %s sample %d: ⟨Y⟩ %.3f / "
          "%.3f, MLE %.3g, drift %.2g\n",
          o.panel, o.i, o.j, o.x, o.y, o.integrable.c_str(), o.sample, o.megno_half, o.megno_label,
          o.mle_label, o.label_drift);
    }
  }
  // MLE distribution of the two classes (how clean the labels are).
  auto range = [&](int label, double OrbitCase::*field, double* low, double* high) {
    *low = std::numeric_limits<double>::infinity();
    *high = -*low;
    for (const OrbitCase& o : orbits) {
      if (o.label != label || !std::isfinite(o.*field)) continue;
      *low = std::min(*low, o.*field);
      *high = std::max(*high, o.*field);
    }
  };
  double lo = 0, hi = 0;
  range(kRegular, &OrbitCase::mle_label, &lo, &hi);
  std::printf("\nMLE(T_label) of the regular orbits: [%.2e, %.2e]; ", lo, hi);
  range(kChaotic, &OrbitCase::mle_label, &lo, &hi);
  std::printf("of the chaotic ones: [%.2e, %.2e].\n", lo, hi);
  range(kRegular, &OrbitCase::megno_label, &lo, &hi);
  std::printf("⟨Y⟩(T_label) regular: [%.3f, %.3f]; ", lo, hi);
  range(kChaotic, &OrbitCase::megno_label, &lo, &hi);
  std::printf("chaotic: [%.1f, %.1f].\n", lo, hi);
  int flips = 0, labelled = 0;
  for (const OrbitCase& o : orbits) {
    if (o.label != kRegular && o.label != kChaotic) continue;
    ++labelled;
    // Would the half-length run have said the same? (⟨Y⟩(T/2) alone, cut 3.)
    const int half_label = o.megno_half > 3 ? kChaotic : kRegular;
    flips += half_label != o.label;
  }
  std::printf("Labels that ⟨Y⟩(T/2) > 3 alone would flip: %d of %d.\n\n", flips, labelled);

  // ---- Scores ----
  Split split;
  for (int k = 0; k < static_cast<int>(orbits.size()); ++k) {
    const OrbitCase& o = orbits[k];
    if (o.validation_only || (o.label != kRegular && o.label != kChaotic)) continue;
    (o.held_out ? split.test : split.train).push_back(k);
  }
  auto chaotic_in = [&](const std::vector<int>& part) {
    return std::count_if(part.begin(), part.end(),
                         [&](int k) { return orbits[k].label == kChaotic; });
  };
  std::printf("Scored: training %zu orbits (%ld chaotic), held-out %zu (%ld chaotic).\n\n",
              split.train.size(), chaotic_in(split.train), split.test.size(),
              chaotic_in(split.test));

  std::printf("## The atlas's own indicators at T = %g (reference)\n\n", config.time);
  PrintScoreHeader();
  const std::pair<const char*, double OrbitCase::*> references[] = {
      {"mle (atlas)", &OrbitCase::mle},     {"megno (atlas)", &OrbitCase::megno},
      {"fli (atlas)", &OrbitCase::fli},     {"rqa_det (atlas)", &OrbitCase::det},
      {"rqa_lam (atlas)", &OrbitCase::lam}, {"rqa_rte (atlas)", &OrbitCase::rte}};
  for (const auto& [name, field] : references) {
    const Score s = ScoreOf(split, orbits, [&](const OrbitCase& o) { return o.*field; });
    PrintScoreRow(name, "", "", "", "", s);
  }

  // Every candidate.
  std::vector<Score> scores(grid.FeatureCount());
  for (int f = 0; f < grid.FeatureCount(); ++f) {
    scores[f] = ScoreOf(split, orbits, [&](const OrbitCase& o) {
      const double v = o.features[f];
      return std::isfinite(v) ? v : -1e300;
    });
  }
  auto describe_row = [&](int f) {
    const Grid::Feature d = grid.Describe(f);
    const Setting& s = grid.settings[d.setting];
    char window[48];
    std::snprintf(window, sizeof window, "%d / %g", s.window, s.window * s.interval);
    PrintScoreRow(d.measure, Fixed(s.interval, 2), window, s.threshold.Name(),
                  d.min_line > 0 ? std::to_string(d.min_line) : "", scores[f]);
  };
  std::vector<int> order(grid.FeatureCount());
  std::iota(order.begin(), order.end(), 0);
  // By training AUC; equal AUCs (several perfect ones) by training Fisher ratio.
  auto finite_or_zero = [](double v) { return std::isfinite(v) ? v : 0.0; };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const double sa = finite_or_zero(scores[a].train_auc), sb = finite_or_zero(scores[b].train_auc);
    if (sa != sb) return sa > sb;
    return finite_or_zero(scores[a].train_fisher) > finite_or_zero(scores[b].train_fisher);
  });

  auto find_setting = [&](double interval, int window, double rate) {
    for (int s = 0; s < static_cast<int>(grid.settings.size()); ++s) {
      const Setting& st = grid.settings[s];
      if (std::abs(st.interval - interval) < 1e-12 && st.window == window && !st.threshold.fixed &&
          std::abs(st.threshold.value - rate) < 1e-12) {
        return s;
      }
    }
    return -1;
  };
  // The defaults before this study: Δs = 0.2, w = 1, rate 5 %, l_min = v_min = 2.
  std::printf("\n## The defaults before the study (Δs 0.2, w 1, rr 0.05, l_min 2)\n\n");
  PrintScoreHeader();
  if (const int s = find_setting(0.2, 1, 0.05); s >= 0) {
    for (const char* m : {"det", "lam"}) describe_row(grid.Index(s, m, 2));
  }
  // Every measure at the config's own matrix setting: first at the config's
  // l_min, v_min and t_min, then over l_min.
  if (const int s =
          find_setting(config.rqa_sample_interval, config.rqa_theiler, config.rqa_recurrence_rate);
      s >= 0) {
    std::printf("\n## The config's RQA (Δs %g, w %d, rr %g; l_min %d, v_min %d, t_min %d)\n\n",
                config.rqa_sample_interval, config.rqa_theiler, config.rqa_recurrence_rate,
                config.rqa_min_diagonal, config.rqa_min_vertical, config.rqa_min_white);
    const std::pair<const char*, int> config_measures[] = {{"rte", config.rqa_min_white},
                                                           {"det", config.rqa_min_diagonal},
                                                           {"lam", config.rqa_min_vertical},
                                                           {"l_max", 0}};
    PrintScoreHeader();
    for (const auto& [measure, min_line] : config_measures) {
      const int f = grid.Index(s, measure, min_line);
      if (f >= 0 && (min_line == 0 || grid.Describe(f).min_line == min_line)) describe_row(f);
    }
    std::printf(
        "\n| measure | chaotic where (training cut) | held-out regular mean ± sd | "
        "held-out chaotic mean ± sd |\n|---|---|---:|---:|\n");
    for (const auto& [measure, min_line] : config_measures) {
      const int f = grid.Index(s, measure, min_line);
      if (f < 0) continue;
      const Score& sc = scores[f];
      std::printf("| %s | %s %s %.4g | %.4g ± %.3g | %.4g ± %.3g |\n", measure, measure,
                  sc.rule.sign > 0 ? ">" : "<", sc.rule.sign * sc.rule.cut, sc.test_mean[0],
                  sc.test_sd[0], sc.test_mean[1], sc.test_sd[1]);
    }
    std::printf(
        "\n## Every measure at the config's setting (Δs %g, w %d, rr %g): held-out AUC "
        "(training AUC) by l_min\n\n| measure |",
        config.rqa_sample_interval, config.rqa_theiler, config.rqa_recurrence_rate);
    for (int l : grid.min_lines) std::printf(" l_min %d |", l);
    std::printf("\n|---|");
    for (std::size_t k = 0; k < grid.min_lines.size(); ++k) std::printf("---:|");
    std::printf("\n");
    for (const char* m : kLineMeasures) {
      std::printf("| %s |", m);
      for (int l : grid.min_lines) {
        const Score& sc = scores[grid.Index(s, m, l)];
        std::printf(" %s (%s) |", Fixed(sc.test_auc).c_str(), Fixed(sc.train_auc).c_str());
      }
      std::printf("\n");
    }
    for (const char* m : kPlainMeasures) {
      const Score& sc = scores[grid.Index(s, m, 0)];
      std::printf("| %s | %s (%s) |\n", m, Fixed(sc.test_auc).c_str(), Fixed(sc.train_auc).c_str());
    }
  }

  std::printf("\n## The %d best candidates (ranked by training AUC)\n\n", options.top);
  PrintScoreHeader();
  for (int k = 0; k < std::min<int>(options.top, static_cast<int>(order.size())); ++k) {
    describe_row(order[k]);
  }

  std::printf("\n## The best of each measure\n\n");
  PrintScoreHeader();
  std::map<std::string, bool> shown;
  for (int f : order) {
    const std::string m = grid.Describe(f).measure;
    if (shown[m]) continue;
    shown[m] = true;
    describe_row(f);
  }

  // The best of each measure restricted to target-rate thresholds, and to fixed ε.
  for (int fixed = 0; fixed < 2; ++fixed) {
    std::printf("\n## The best of each measure, %s thresholds only\n\n",
                fixed ? "fixed-ε" : "target-rate");
    PrintScoreHeader();
    std::map<std::string, bool> seen;
    for (int f : order) {
      const Grid::Feature d = grid.Describe(f);
      if (grid.settings[d.setting].threshold.fixed != (fixed == 1) || seen[d.measure]) continue;
      seen[d.measure] = true;
      describe_row(f);
    }
  }

  // Sensitivity of the focus measure around the config's choice: over Δs × w
  // at the config's threshold and the config's minimum length of its lines,
  // and over threshold × l_min at the config's Δs and w.
  const int focus_min_line = options.focus == "rte"   ? config.rqa_min_white
                             : options.focus == "det" ? config.rqa_min_diagonal
                             : options.focus == "lam" ? config.rqa_min_vertical
                                                      : 0;
  int focus = -1;
  if (const int s =
          find_setting(config.rqa_sample_interval, config.rqa_theiler, config.rqa_recurrence_rate);
      s >= 0) {
    focus = grid.Index(s, options.focus, focus_min_line);
  }
  if (focus >= 0) {
    const Grid::Feature best = grid.Describe(focus);
    const Setting& best_setting = grid.settings[best.setting];
    std::printf("\n## Sensitivity of %s (%s, l_min %d): held-out AUC over Δs × w\n\n",
                best.measure.c_str(), best_setting.threshold.Name().c_str(), best.min_line);
    std::printf("| Δs | w (samples / time): held-out AUC |\n|---:|---|\n");
    for (double ds : grid.intervals) {
      std::printf("| %g |", ds);
      for (int s = 0; s < static_cast<int>(grid.settings.size()); ++s) {
        const Setting& st = grid.settings[s];
        if (st.interval != ds || st.threshold.fixed != best_setting.threshold.fixed ||
            st.threshold.value != best_setting.threshold.value) {
          continue;
        }
        const int f = grid.Index(s, best.measure, best.min_line);
        std::printf(" %d / %g: %s;", st.window, st.window * ds, Fixed(scores[f].test_auc).c_str());
      }
      std::printf(" |\n");
    }
    std::printf(
        "\n## Sensitivity of %s (Δs %g, w %d): held-out AUC (training AUC) over the "
        "threshold × l_min\n\n| threshold |",
        best.measure.c_str(), best_setting.interval, best_setting.window);
    for (int l : grid.min_lines) std::printf(" l_min %d |", l);
    std::printf("\n|---|");
    for (std::size_t k = 0; k < grid.min_lines.size(); ++k) std::printf("---:|");
    std::printf("\n");
    for (int s = 0; s < static_cast<int>(grid.settings.size()); ++s) {
      const Setting& st = grid.settings[s];
      if (st.interval != best_setting.interval || st.window != best_setting.window) continue;
      std::printf("| %s |", st.threshold.Name().c_str());
      for (int l : grid.min_lines) {
        const Score& sc = scores[grid.Index(s, best.measure, l)];
        std::printf(" %s (%s) |", Fixed(sc.test_auc).c_str(), Fixed(sc.train_auc).c_str());
      }
      std::printf("\n");
    }
  }

  if (!options.csv.empty()) {
    std::ofstream out(options.csv);
    out << "panel,i,j,sample,x,y,integrable,validation_only,held_out,label,mle_label,megno_label,"
           "mle_half,megno_half,label_drift,mle,megno,fli,det,lam";
    const int shown_features = std::min<int>(options.top, static_cast<int>(order.size()));
    for (int k = 0; k < shown_features; ++k) {
      const Grid::Feature d = grid.Describe(order[k]);
      const Setting& s = grid.settings[d.setting];
      out << "," << d.measure << "_ds" << s.interval << "_w" << s.window << "_"
          << (s.threshold.fixed ? "eps" : "rr") << s.threshold.value << "_l" << d.min_line;
    }
    out << "\n";
    out.precision(17);
    for (const OrbitCase& o : orbits) {
      out << o.panel << "," << o.i << "," << o.j << "," << o.sample << "," << o.x << "," << o.y
          << "," << o.integrable << "," << o.validation_only << "," << o.held_out << "," << o.label
          << "," << o.mle_label << "," << o.megno_label << "," << o.mle_half << "," << o.megno_half
          << "," << o.label_drift << "," << o.mle << "," << o.megno << "," << o.fli << "," << o.det
          << "," << o.lam;
      for (int k = 0; k < shown_features; ++k) out << "," << o.features[order[k]];
      out << "\n";
    }
  }
  return 0;
}

}  // namespace
}  // namespace atlas

int main(int argc, char** argv) { return atlas::Run(argc, argv); }
