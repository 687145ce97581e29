// The result schema: every value a sweep writes, described once.
//
// kResultColumns is the one table of the atlas's output (after REBOUND's
// reb_binarydata_field_descriptor): each row names a column, its type, its
// extent (one value per panel, per cell or per sample of the cell's
// ensemble), its number of components, the layer that fills it, its units,
// long name and exact definition. The cell evaluator fills a CellResult by
// column, and everything else is driven by the table: the binary tile codec,
// the CSV writer and reader, the netCDF writer, the figure reader, merge,
// and the column reference (docs/output-columns.md is `atlas schema
// --markdown`). Adding a column is one row here plus the code computing it:
//
//   // in kResultColumns:
//   {"mle_max", ValueType::kFloat64, Extent::kCell, 1, Layer::kIndicators, "1",
//    "largest MLE of the ensemble", "", "max of sample_mle over the ok samples."},
//   // in CellEvaluator::Evaluate:
//   cell.Set(Col("mle_max"), *std::max_element(mle.begin(), mle.end()));
//
// Col("name") is consteval: a name that is not in the table does not compile.
// Values are held as doubles (an int32 or a category code is exact in one);
// NaN is "missing" for every type (an absent layer, a sample off the energy
// surface). Per-cell and per-panel columns go to atlas.csv and atlas.nc,
// per-sample ones to atlas.nc only (a CSV row is one cell).
#ifndef ATLAS_SWEEP_CONFIG_RESULT_SCHEMA_H_
#define ATLAS_SWEEP_CONFIG_RESULT_SCHEMA_H_

#include <cstdint>
#include <iterator>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sweep/config/cell_key.h"

namespace atlas {

enum class ValueType : std::uint8_t {
  kFloat64,   // IEEE double; CSV %.17g, "nan" when missing
  kInt32,     // integer; CSV digits, "nan" when missing; on disk kMissingInt32
  kCategory,  // one of `flags` (CF flag_values); CSV: its meaning
  kFlagMask,  // a sum of `flags` (CF flag_masks); CSV: the status reasons
};

// How many values a column has, which is also its netCDF dimensions. The
// CSV repeats every value but the per-sample ones in each cell's row.
//
// With an energy axis (more than one ensemble.energy) a cell is one body on
// one slice: kCell and kSample gain the dimension `energy` after `panel`,
// and kCellOverEnergy holds what is derived over a body's slices.
enum class Extent : std::uint8_t {
  kPanel,   // one per panel: (panel)
  kAlongX,  // one per column of the grid, the same in every panel: (x)
  kAlongY,  // one per row of the grid: (y)
  kCell,    // one per cell: (panel, y, x); with an energy axis (panel, energy, y, x)
  kSample,  // one per sample of the cell's ensemble: (panel[, energy], y, x, sample); atlas.nc only
  kAlongEnergy,     // one per slice of the energy axis: (energy)
  kSlice,           // one per panel and slice: (panel, energy)
  kCellOverEnergy,  // one per body over all its slices: (panel, y, x)
};

enum class Layer : std::uint8_t {
  kCell,        // where the cell is and what body it holds: always
  kAnalytic,    // Milnor curvature ([layers] analytic)
  kBalance,     // Staude rotations ([layers] balance)
  kEnsemble,    // the integration of the samples: always
  kIndicators,  // MLE, FLI, MEGNO, RQA ([layers] indicators)
  kGali,        // GALI_k on the indicators' orbit ([layers] gali, opt-in)
  kOfli,        // the orthogonal FLI on the indicators' orbit ([layers] ofli, opt-in)
  kEnergy,      // the energy axis and what is derived over it (on with more than one energy)
  kTimeScale,   // the unit of the cell's times (on with ensemble.scale_time)
};

// A layer's row: its name (that of its [layers] key, layers.<name>, but for
// the energy axis's, on exactly when ensemble.energy has several values) and
// whether it is opt-in. An opt-in layer is off by default, and its columns
// are part of a result — atlas.csv, atlas.nc, the tiles, the manifest's
// `columns` — only when it was computed (ResultColumns below); every other
// layer's columns are in every result, missing (NaN) where it was switched
// off. This flag is the one place that decides it.
struct LayerInfo {
  Layer layer;
  std::string_view name;
  bool opt_in;
};
inline constexpr LayerInfo kLayerTable[] = {
    {Layer::kCell, "cell", false},
    {Layer::kAnalytic, "analytic", false},
    {Layer::kBalance, "balance", false},
    {Layer::kEnsemble, "ensemble", false},
    {Layer::kIndicators, "indicators", false},
    {Layer::kGali, "gali", true},
    {Layer::kOfli, "ofli", true},
    {Layer::kEnergy, "energy", true},         // no [layers] key: on with an energy axis
    {Layer::kTimeScale, "time_scale", true},  // no [layers] key: on with ensemble.scale_time
};
constexpr bool IsOptIn(Layer layer) {
  for (const LayerInfo& row : kLayerTable) {
    if (row.layer == layer) return row.opt_in;
  }
  return false;
}

// A value of a category or a bit of a flag mask, with what it means.
struct FlagMeaning {
  int value;
  std::string_view meaning;      // CF flag_meanings word, and the CSV text
  std::string_view description;  // for the docs
};

// What a per-cell column's values are on an atlas panel, which decides its
// colour bar (figures/colour_scale.h): continuous, or levels — integers (a
// count or a 0/1 flag: one block per integer) or k/n of the ensemble's n
// samples (one block per k).
enum class LayerValues : std::uint8_t { kContinuous, kInteger, kFraction };

// The value a layer's colour bar marks, against which its cells' 95 %
// intervals are read: indicators.chaos_threshold (the MLE), one half (a
// fraction: are most samples chaotic?), or none.
enum class LayerThreshold : std::uint8_t { kNone, kChaosThreshold, kHalf };

// How a column is drawn as a layer of the atlas (figures/atlas_figure.h).
// Which columns can be drawn follows from the row (IsDrawable); these say
// only how. Every field has a default, so a row sets what differs.
struct ColumnPlot {
  std::string_view title = {};  // the panel's title; "": long_name, capitalised
  std::string_view label = {};  // the colour bar's quantity; "": long_name
  std::string_view unit = {};   // printed after the label in parentheses; "": none
  // kContinuous is read as kInteger for an int32 column.
  LayerValues values = LayerValues::kContinuous;
  bool unit_range = false;  // natural limits [0, 1] (a fraction); else percentiles
  // The columns of the value's 95 % interval, hatched where it contains the
  // threshold; empty: none.
  std::string_view interval_lower = {}, interval_upper = {};
  LayerThreshold threshold = LayerThreshold::kNone;
  // A status flag under which the cell's value is not to be trusted, and
  // what the legend calls such cells (a blow-up or samples off the energy
  // surface fail every indicator and GALI column without saying so here).
  std::string_view failed_by = {}, failed_label = {};
  // A count column (over the energy axis) whose cells above 0 rest on a
  // slice where a sample blew up: hatched so, in a hatch of their own; empty: none.
  std::string_view blowup_by = {};
  // A function of the body's moments alone, the same on every μ panel (the
  // Milnor curvature of the metric, the triangle inequality): the atlas
  // draws it once, titled without μ.
  bool same_for_every_mu = false;
};

struct ColumnDescriptor {
  std::string_view name;  // CSV header (name_1… for components) and netCDF variable
  ValueType type;
  Extent extent;
  int components;  // 1, or 3 (CSV name_1..name_3; netCDF dimension `component`)
  Layer layer;
  std::string_view units;          // UDUNITS ("1": dimensionless); "" for flags
  std::string_view long_name;      // CF long_name
  std::string_view standard_name;  // CF standard_name, "" where CF has none
  std::string_view description;    // the exact definition
  std::span<const FlagMeaning> flags = {};
  // A per-sample indicator whose distribution over an ensemble is skewed (a
  // long tail of chaotic samples far above the regular ones): its mean's
  // interval is a bootstrap one, not ± its standard error (sweep/evaluation/intervals.h).
  bool skewed = false;
  ColumnPlot plot = {};  // per-cell numbers only: how the atlas draws it
};

// What the regime column can say (core/invariants.h Regime).
inline constexpr FlagMeaning kRegimeFlags[] = {
    {0, "generic", "none of the cases below"},
    {1, "spherical", "I1 = I2 = I3"},
    {2, "euler", "mu = 0: the free Euler top"},
    {3, "lagrange", "two equal moments with mu on the symmetry axis"},
    {4, "kovalevskaya", "two moments twice the third, mu in the plane of the equal ones"},
    {5, "goryachev_chaplygin",
     "two moments four times the third, mu in the plane of the equal ones (integrable on area 0)"},
};

// The bits of a cell's status, in the order its CSV text lists them.
inline constexpr FlagMeaning kStatusFlags[] = {
    {1, "analytic_off", "the analytic layer was switched off (CSV: analytic:off)"},
    {2, "balance_off", "the balance layer was switched off (CSV: balance:off)"},
    {4, "balance_unmatched_starts",
     "Ceres starts reached rotations the one-dimensional count missed; they are counted too "
     "(CSV: balance:unmatched_starts=N, N = balance_unmatched_starts)"},
    {8, "indicators_off", "the indicator layer was switched off (CSV: indicators:off)"},
    {16, "blowup", "some samples blew up (CSV: blowup:k/n, k = n_blowup, n = ensemble.samples)"},
    {32, "off_surface",
     "some samples found no point of the energy surface (CSV: off_surface:k/n, k = n_off_surface)"},
    {64, "balance_undecided_stability",
     "some Staude rotations sit on a spectral collision the leaf spectrum cannot resolve; they "
     "are in n_staude, not in n_staude_stable (CSV: balance:undecided_stability=k/n, "
     "k = n_staude_undecided, n = n_staude)"},
};

// Where the chaotic fraction's onset over the energy axis lies.
inline constexpr FlagMeaning kOnsetFlags[] = {
    {0, "found", "between two slices: onset_energy is interpolated between them"},
    {1, "at_lowest",
     "already at the lowest slice: onset_energy is that slice's energy, an upper bound"},
    {2, "never", "at no slice: onset_energy is missing"},
};

inline constexpr FlagMeaning kSampleStatusFlags[] = {
    {0, "ok", "the orbit finished and its values enter the cell's means"},
    {1, "blowup",
     "the orbit stopped (non-finite state, integrator failure) or its energy drifted beyond "
     "integration.blowup_energy_drift; its indicators are missing"},
    {2, "off_surface", "no draw landed on the energy surface; every value is missing"},
};

// A row's `flags` and `skewed` by name, for the rows that set `skewed`.
inline constexpr std::span<const FlagMeaning> kNoFlags = {};
inline constexpr bool kSkewed = true;
inline constexpr bool kNotSkewed = false;

// Definitions shared by several rows.
// The units of docs/model.md, by kind (RATE, TIME, ENERGY, NATS or NONE): as
// a panel's colour bar prints it after the label (ATLAS_LABEL_), and as the
// definition names it (ATLAS_UNIT_), which atlas.nc writes as the variable's
// comment (its `units` attribute is "1": the numbers are dimensionless).
#define ATLAS_LABEL_RATE "t\u2080\u207b\u00b9"
#define ATLAS_LABEL_TIME "t\u2080"
#define ATLAS_LABEL_ENERGY "units of |\u03bc|"
#define ATLAS_LABEL_NATS "nats"
#define ATLAS_LABEL_NONE ""
#define ATLAS_UNIT_RATE " Unit: 1/t0, t0 = sqrt(I1/|mu|) the model's time unit (docs/model.md)."
#define ATLAS_UNIT_TIME " Unit: t0 = sqrt(I1/|mu|), the model's time unit (docs/model.md)."
#define ATLAS_UNIT_ENERGY " Unit: |mu|, the model's unit of energy and torque (docs/model.md)."
#define ATLAS_UNIT_NATS " Unit: nats."
#define ATLAS_UNIT_NONE ""
#define ATLAS_OK_SAMPLES " over the ok samples (sample_status = ok)"
#define ATLAS_STD(of)                                                                    \
  "Population standard deviation (ddof = 0) of " of ATLAS_OK_SAMPLES ": xarray's ds." of \
  ".std('sample')."
#define ATLAS_QUANTILE(which, of)                                    \
  which " of " of ATLAS_OK_SAMPLES                                   \
        ", linearly interpolated between order statistics (numpy's " \
        "and xarray's default method): ds." of ".quantile(q, 'sample')."
// A per-cell float64 column with its ColumnPlot `plot`.
#define ATLAS_CELL_COLUMN(name, layer, long, description, plot)                               \
  ColumnDescriptor {                                                                          \
    name, ValueType::kFloat64, Extent::kCell, 1, layer, "1", long, "", description, kNoFlags, \
        kNotSkewed, plot                                                                      \
  }
// `short` names the indicator in a panel's title and colour bar ("MLE"),
// `unit_text` is its unit there ("" if none); `unit` below is a unit's kind.
#define ATLAS_SPREAD_PLOT(statistic, short, unit_text) \
  ColumnPlot { .title = short " " statistic, .label = statistic " of " short, .unit = unit_text }
#define ATLAS_SPREAD(name, of, layer, long, short, unit)                                   \
  ATLAS_CELL_COLUMN(name "_std", layer, "standard deviation of " long,                     \
                    ATLAS_STD(of) ATLAS_UNIT_##unit,                                       \
                    ATLAS_SPREAD_PLOT("standard deviation", short, ATLAS_LABEL_##unit)),   \
      ATLAS_CELL_COLUMN(name "_q1", layer, "first quartile of " long,                      \
                        ATLAS_QUANTILE("First quartile (q = 0.25)", of) ATLAS_UNIT_##unit, \
                        ATLAS_SPREAD_PLOT("first quartile", short, ATLAS_LABEL_##unit)),   \
      ATLAS_CELL_COLUMN(name "_median", layer, "median of " long,                          \
                        ATLAS_QUANTILE("Median (q = 0.5)", of) ATLAS_UNIT_##unit,          \
                        ATLAS_SPREAD_PLOT("median", short, ATLAS_LABEL_##unit)),           \
      ATLAS_CELL_COLUMN(name "_q3", layer, "third quartile of " long,                      \
                        ATLAS_QUANTILE("Third quartile (q = 0.75)", of) ATLAS_UNIT_##unit, \
                        ATLAS_SPREAD_PLOT("third quartile", short, ATLAS_LABEL_##unit))

// The 95 % intervals of the estimates (sweep/evaluation/intervals.h, docs/indicators.md).
#define ATLAS_WILSON_LOWER(of)                           \
  "Lower bound of the 95 % Wilson score interval of " of \
  ": (k + z^2/2 - z sqrt(k (n - k)/n "                   \
  "+ z^2/4)) / (n + z^2), k the count (" of              \
  " n_ok), n = n_ok, z = 1.959963984540054 (the "        \
  "0.975 normal quantile); exactly 0 at k = 0. Missing where " of " is."
#define ATLAS_WILSON_UPPER                                                                    \
  "Upper bound of the same interval: (k + z^2/2 + z sqrt(k (n - k)/n + z^2/4)) / (n + z^2); " \
  "exactly 1 at k = n."
// A fraction of the ensemble `of`: levels k/n on [0, 1], its Wilson
// interval (of_lower, of_upper) read against one half.
#define ATLAS_FRACTION_PLOT(title_text, of)                                    \
  ColumnPlot {                                                                 \
    .title = title_text, .values = LayerValues::kFraction, .unit_range = true, \
    .interval_lower = of "_lower", .interval_upper = of "_upper",              \
    .threshold = LayerThreshold::kHalf                                         \
  }
// A bound's panel: "<short> lower bound", its colour bar "<bound> (<unit>)".
#define ATLAS_BOUND_PLOT(short, bound, unit_text, fraction) \
  ColumnPlot { .title = short " " bound, .label = bound, .unit = unit_text, .unit_range = fraction }
#define ATLAS_WILSON(of, layer, long, short)                                                   \
  ATLAS_CELL_COLUMN(of "_lower", layer, "lower 95 % Wilson bound of " long,                    \
                    ATLAS_WILSON_LOWER(of), ATLAS_BOUND_PLOT(short, "lower bound", "", true)), \
      ATLAS_CELL_COLUMN(of "_upper", layer, "upper 95 % Wilson bound of " long,                \
                        ATLAS_WILSON_UPPER, ATLAS_BOUND_PLOT(short, "upper bound", "", true))
#define ATLAS_BOOTSTRAP_LOWER(of, sample)                                                      \
  "Lower bound of the 95 % percentile bootstrap interval of " of ", " sample                   \
  " being skewed: the 50th smallest of the means of B = 1999 resamples of its n_ok ok values " \
  "(each resample n_ok of them drawn with replacement; numpy's quantile(means, 0.025, "        \
  "method='inverted_cdf')). The indices come from Philox4x32-10 keyed by ensemble.seed, "      \
  "counter (i, j, 2^31 + panel, block), so the bounds are the same bits on any thread, rank "  \
  "or shard. Missing where n_ok < 2."
#define ATLAS_BOOTSTRAP_UPPER                                                       \
  "Upper bound of the same interval: the 50th largest of the 1999 resampled means " \
  "(quantile 0.975, method='inverted_cdf')."
#define ATLAS_BOOTSTRAP(of, sample, layer, long, short, unit)                           \
  ATLAS_CELL_COLUMN(of "_lower", layer, "lower 95 % bootstrap bound of " long,          \
                    ATLAS_BOOTSTRAP_LOWER(of, sample) ATLAS_UNIT_##unit,                \
                    ATLAS_BOUND_PLOT(short, "lower bound", ATLAS_LABEL_##unit, false)), \
      ATLAS_CELL_COLUMN(of "_upper", layer, "upper 95 % bootstrap bound of " long,      \
                        ATLAS_BOOTSTRAP_UPPER ATLAS_UNIT_##unit,                        \
                        ATLAS_BOUND_PLOT(short, "upper bound", ATLAS_LABEL_##unit, false))
#define ATLAS_STANDARD_ERROR_OF(of, sample)                      \
  "Standard error of " of ": s / sqrt(n_ok), s^2 = sum (x - " of \
  ")^2 / (n_ok - 1) over the "                                   \
  "ok values x of " sample ": xarray's ds." sample               \
  ".std('sample', ddof=1) / sqrt(n_ok). "                        \
  "Missing where n_ok < 2."
#define ATLAS_STANDARD_ERROR(of, sample, layer, long, short, unit)         \
  ATLAS_CELL_COLUMN(of "_se", layer, "standard error of " long,            \
                    ATLAS_STANDARD_ERROR_OF(of, sample) ATLAS_UNIT_##unit, \
                    ATLAS_BOUND_PLOT(short, "standard error", ATLAS_LABEL_##unit, false))

inline constexpr ColumnDescriptor kResultColumns[] = {
    // --- The cell: its place in the atlas and its body. The first 24 per-cell
    // columns are the documented atlas.csv contract, in its order.
    {"panel", ValueType::kInt32, Extent::kPanel, 1, Layer::kCell, "1", "atlas panel", "",
     "Index (from 0) of the panel: the entry of body.mu this cell's body carries."},
    {"mu", ValueType::kFloat64, Extent::kPanel, 3, Layer::kCell, "1",
     "centre-of-mass vector times the weight", "",
     "mu = (m1, m2, m3), the radius vector of the centre of mass times the weight, in the body "
     "frame: the panel's entry of body.mu." ATLAS_UNIT_ENERGY},
    {"i", ValueType::kInt32, Extent::kAlongX, 1, Layer::kCell, "1", "cell index along x", "",
     "Index (from 0) of the cell along x."},
    {"j", ValueType::kInt32, Extent::kAlongY, 1, Layer::kCell, "1", "cell index along y", "",
     "Index (from 0) of the cell along y."},
    {"x", ValueType::kFloat64, Extent::kAlongX, 1, Layer::kCell, "1", "inertia ratio I2/I1", "",
     "x = I2/I1 at the cell centre; the centres span grid.x: x_i = x_min + (x_max - x_min) i / "
     "(nx - 1), the midpoint if nx = 1, computed exactly from the decimals grid.x is written in "
     "and rounded once: a centre that is a decimal number is exactly that number's double "
     "(x_9 = 1 on the default grid, so ds.sel(x=1.0) finds it). The cell's body is "
     "I = I1 (1, x, y)."},
    {"y", ValueType::kFloat64, Extent::kAlongY, 1, Layer::kCell, "1", "inertia ratio I3/I1", "",
     "y = I3/I1 at the cell centre, spanning grid.y likewise."},
    {"physical", ValueType::kInt32, Extent::kCell, 1, Layer::kCell, "1",
     "body obeys the triangle inequality", "",
     "1 where I obeys the triangle inequality I_i <= I_j + I_k (x + y >= 1 and |x - y| <= 1), "
     "the boundary included (within 4 eps (I1 + I2 + I3), the rounding of the moments), else 0.",
     kNoFlags, kNotSkewed,
     ColumnPlot{.title = "Physical bodies",
                .label = "1: triangle inequality holds",
                .same_for_every_mu = true}},
    {"regime", ValueType::kCategory, Extent::kCell, 1, Layer::kCell, "", "integrable case", "",
     "The integrable case the body (I, mu) is, recognised with a relative tolerance of 1e-9 on "
     "the ratios, or generic.",
     kRegimeFlags},
    {"ricci", ValueType::kFloat64, Extent::kCell, 3, Layer::kAnalytic, "1",
     "principal Ricci curvatures", "",
     "(r1, r2, r3) of the left-invariant metric <X, Y> = X^T I Y on su(2) (Milnor 1976), in "
     "units of 1/I1: with l_i = I_i / sqrt(I1 I2 I3) and m_i = (l1 + l2 + l3)/2 - l_i, "
     "r1 = 2 m2 m3, r2 = 2 m1 m3, r3 = 2 m1 m2. The signature is (+,+,+) exactly on the "
     "physical region, (+,0,0) on its boundary, (+,-,-) outside.",
     // Drawn by component: "Ricci curvature r\u2081", "r\u2081 (units of 1/I\u2081)".
     kNoFlags, kNotSkewed,
     ColumnPlot{.title = "Ricci curvature",
                .label = "r",
                .unit = "units of 1/I\u2081",
                .same_for_every_mu = true}},
    {"scalar_curvature", ValueType::kFloat64, Extent::kCell, 1, Layer::kAnalytic, "1",
     "Milnor scalar curvature", "", "S = r1 + r2 + r3, in units of 1/I1 (3/2 for the sphere).",
     kNoFlags, kNotSkewed,
     ColumnPlot{.title = "Milnor scalar curvature",
                .label = "S",
                .unit = "units of 1/I\u2081",
                .same_for_every_mu = true}},
    {"n_staude", ValueType::kInt32, Extent::kCell, 1, Layer::kBalance, "1",
     "number of Staude rotations at H = h", "",
     "Staude's permanent rotations (Omega = w e, Gamma = +-e, e on the cone det(e, Ie, mu) = 0) "
     "at the energy h of the cell's slice (ensemble.energy): both senses of rotation, equilibria "
     "excluded, a symmetric continuum counted once by its representative.",
     kNoFlags, kNotSkewed, ColumnPlot{.title = "Staude rotations", .label = "number of rotations"}},
    {"n_staude_stable", ValueType::kInt32, Extent::kCell, 1, Layer::kBalance, "1",
     "number of spectrally stable Staude rotations", "",
     "Of n_staude, those spectrally stable on their symplectic leaf: every eigenvalue of the "
     "linearisation (the two Casimir zeros removed) on the imaginary axis, from its even "
     "characteristic polynomial. Rotations whose spectrum is a collision within its "
     "resolution are not counted (n_staude_undecided).",
     // An undecided rotation is no failure: it sits where the linearisation
     // is degenerate, e.g. on the lines where the rotation about mu changes
     // stability (docs/model.md); the count is a lower bound there.
     kNoFlags, kNotSkewed,
     ColumnPlot{.title = "Stable Staude rotations",
                .label = "number of stable rotations",
                .failed_by = "balance_undecided_stability",
                .failed_label = "stability undecided"}},
    {"mle_mean", ValueType::kFloat64, Extent::kCell, 1, Layer::kIndicators, "1",
     "mean maximal Lyapunov exponent", "",
     "Mean of sample_mle" ATLAS_OK_SAMPLES "." ATLAS_UNIT_RATE, kNoFlags, kNotSkewed,
     ColumnPlot{.title = "Largest Lyapunov exponent",
                .label = "mean MLE \u27e8\u03bb\u27e9",
                .unit = ATLAS_LABEL_RATE,
                .interval_lower = "mle_mean_lower",
                .interval_upper = "mle_mean_upper",
                .threshold = LayerThreshold::kChaosThreshold}},
    {"chaotic_fraction", ValueType::kFloat64, Extent::kCell, 1, Layer::kIndicators, "1",
     "fraction of chaotic samples", "",
     "Share of the ok samples whose sample_mle exceeds indicators.chaos_threshold.", kNoFlags,
     kNotSkewed, ATLAS_FRACTION_PLOT("Chaotic fraction", "chaotic_fraction")},
    {"megno_mean", ValueType::kFloat64, Extent::kCell, 1, Layer::kIndicators, "1", "mean MEGNO", "",
     "Mean of sample_megno" ATLAS_OK_SAMPLES ".", kNoFlags, kNotSkewed,
     ColumnPlot{.title = "MEGNO", .label = "mean \u27e8Y\u27e9 (2: quasi-periodic)"}},
    {"fli_mean", ValueType::kFloat64, Extent::kCell, 1, Layer::kIndicators, "1",
     "mean fast Lyapunov indicator", "", "Mean of sample_fli" ATLAS_OK_SAMPLES ".", kNoFlags,
     kNotSkewed, ColumnPlot{.title = "Fast Lyapunov indicator", .label = "mean FLI"}},
    {"rqa_det", ValueType::kFloat64, Extent::kCell, 1, Layer::kIndicators, "1",
     "mean RQA determinism", "", "Mean of sample_rqa_det" ATLAS_OK_SAMPLES ".", kNoFlags,
     kNotSkewed, ColumnPlot{.title = "RQA determinism", .label = "mean RQA DET"}},
    {"rqa_lam", ValueType::kFloat64, Extent::kCell, 1, Layer::kIndicators, "1",
     "mean RQA laminarity", "", "Mean of sample_rqa_lam" ATLAS_OK_SAMPLES ".", kNoFlags, kNotSkewed,
     ColumnPlot{.title = "RQA laminarity", .label = "mean RQA LAM"}},
    {"energy_drift_max", ValueType::kFloat64, Extent::kCell, 1, Layer::kEnsemble, "1",
     "largest energy drift of the ensemble", "",
     "Largest sample_energy_drift" ATLAS_OK_SAMPLES "." ATLAS_UNIT_ENERGY, kNoFlags, kNotSkewed,
     ColumnPlot{.title = "Largest energy drift",
                .label = "max |H(t) \u2212 H(0)|",
                .unit = ATLAS_LABEL_ENERGY}},
    {"status", ValueType::kFlagMask, Extent::kCell, 1, Layer::kCell, "", "cell status",
     "status_flag",
     "ok, or the reasons, ';'-separated, in this order: analytic:off, balance:off, "
     "balance:unmatched_starts=N, indicators:off, blowup:k/n, off_surface:k/n, "
     "balance:undecided_stability=k/n. In atlas.nc the "
     "bits of the reasons (flag_masks; 0 = ok).",
     kStatusFlags},
    // --- The energy axis (only with more than one ensemble.energy).
    {"energy_index", ValueType::kInt32, Extent::kAlongEnergy, 1, Layer::kEnergy, "1",
     "slice index along the energy axis", "", "Index (from 0) of the slice in ensemble.energy."},
    {"energy", ValueType::kFloat64, Extent::kAlongEnergy, 1, Layer::kEnergy, "1",
     "energy of the slice as configured", "",
     "The slice's value of ensemble.energy, in increasing order: the energy h (" ATLAS_LABEL_ENERGY
     "), or with ensemble.energy_relative the panel-free (h + |mu|)/|mu| (0 at the hanging "
     "equilibrium). A CF coordinate: ds.sel(energy=...) picks a slice."},
    {"energy_absolute", ValueType::kFloat64, Extent::kSlice, 1, Layer::kEnergy, "1",
     "energy h of the slice on the panel", "",
     "The energy h of the samples of the panel's slice: energy, or (energy - 1) |mu| with "
     "ensemble.energy_relative." ATLAS_UNIT_ENERGY},
    // --- The time scale (only with ensemble.scale_time).
    {"time_scale", ValueType::kFloat64, Extent::kCell, 1, Layer::kTimeScale, "1",
     "time scale of the cell's orbits", "",
     "tau = sqrt(I_min / (2(h + |mu|))), 1/omega_max of the fastest rotation on the energy "
     "surface (a spin about the axis of least moment with all of h + |mu| kinetic, "
     "docs/model.md): the unit in which ensemble.scale_time reads integration.dt, "
     "integration.time and the indicators' times. A sample is chaotic where "
     "sample_mle * time_scale > indicators.chaos_threshold; sample_mle, the MLE columns and "
     "the GALI alignment times stay in t0." ATLAS_UNIT_TIME,
     kNoFlags, kNotSkewed,
     ColumnPlot{.title = "Time scale", .label = "\u03c4 = 1/\u03c9_max", .unit = ATLAS_LABEL_TIME}},
    // --- After the contract: the ensemble's counts and spread.
    {"n_ok", ValueType::kInt32, Extent::kCell, 1, Layer::kEnsemble, "1", "number of ok samples", "",
     "Samples whose orbit finished within the energy bound: the means and spreads are over "
     "these.",
     kNoFlags, kNotSkewed, ColumnPlot{.title = "Ok samples", .label = "number of ok samples"}},
    {"n_blowup", ValueType::kInt32, Extent::kCell, 1, Layer::kEnsemble, "1",
     "number of blown-up samples", "", "Samples with sample_status = blowup.", kNoFlags, kNotSkewed,
     ColumnPlot{.title = "Blown-up samples"}},
    {"n_off_surface", ValueType::kInt32, Extent::kCell, 1, Layer::kEnsemble, "1",
     "number of samples off the energy surface", "", "Samples with sample_status = off_surface.",
     kNoFlags, kNotSkewed,
     ColumnPlot{.title = "Samples off the surface", .label = "number off the surface"}},
    {"balance_unmatched_starts", ValueType::kInt32, Extent::kCell, 1, Layer::kBalance, "1",
     "Ceres starts that the one-dimensional count missed", "",
     "Distinct rotations the balance.starts seeded Ceres starts reached that were not among the "
     "roots of the one-dimensional count along Staude's cone even after a Newton polish, and "
     "that the polish took to round-off (0 when the two agree); they are counted in n_staude. "
     "A start that matches no root and does not polish to round-off stalled near one (where "
     "branches of the family cross) and is dropped.",
     kNoFlags, kNotSkewed,
     ColumnPlot{.title = "Unmatched Ceres starts", .label = "number of starts"}},
    {"n_staude_undecided", ValueType::kInt32, Extent::kCell, 1, Layer::kBalance, "1",
     "Staude rotations of undecided stability", "",
     "Rotations among n_staude whose leaf spectrum is a collision within its resolution (a "
     "Hamiltonian-Hopf threshold, a fold of the family): neither stable nor unstable is "
     "certain, so they are not counted in n_staude_stable.",
     kNoFlags, kNotSkewed,
     ColumnPlot{.title = "Undecided Staude rotations", .label = "number of undecided rotations"}},
    {"rqa_rte", ValueType::kFloat64, Extent::kCell, 1, Layer::kIndicators, "1",
     "mean RQA recurrence-time entropy", "",
     "Mean of sample_rqa_rte" ATLAS_OK_SAMPLES ": the RQA measure that separates regular from "
     "chaotic orbits best (docs/rqa-study.md), low on regular cells, high on chaotic ones.",
     // About 2 nats on regular cells, 4 to 5 on chaotic ones; 0 is an orbit
     // with one return time.
     kNoFlags, kNotSkewed,
     ColumnPlot{.title = "Recurrence-time entropy", .label = "RQA RTE (nats; high: chaotic)"}},
    ATLAS_SPREAD("mle", "sample_mle", Layer::kIndicators, "the maximal Lyapunov exponent", "MLE",
                 RATE),
    ATLAS_SPREAD("megno", "sample_megno", Layer::kIndicators, "MEGNO", "MEGNO", NONE),
    ATLAS_SPREAD("fli", "sample_fli", Layer::kIndicators, "the fast Lyapunov indicator", "FLI",
                 NONE),
    ATLAS_SPREAD("rqa_det", "sample_rqa_det", Layer::kIndicators, "RQA determinism", "RQA DET",
                 NONE),
    ATLAS_SPREAD("rqa_lam", "sample_rqa_lam", Layer::kIndicators, "RQA laminarity", "RQA LAM",
                 NONE),
    ATLAS_SPREAD("rqa_rte", "sample_rqa_rte", Layer::kIndicators, "the RQA recurrence-time entropy",
                 "RQA RTE", NATS),
    ATLAS_WILSON("chaotic_fraction", Layer::kIndicators, "the chaotic fraction",
                 "Chaotic fraction"),
    ATLAS_BOOTSTRAP("mle_mean", "sample_mle", Layer::kIndicators, "the mean MLE", "Mean MLE", RATE),
    ATLAS_BOOTSTRAP("megno_mean", "sample_megno", Layer::kIndicators, "the mean MEGNO",
                    "Mean MEGNO", NONE),
    ATLAS_BOOTSTRAP("fli_mean", "sample_fli", Layer::kIndicators, "the mean FLI", "Mean FLI", NONE),
    ATLAS_STANDARD_ERROR("rqa_det", "sample_rqa_det", Layer::kIndicators,
                         "the mean RQA determinism", "Mean RQA DET", NONE),
    ATLAS_STANDARD_ERROR("rqa_lam", "sample_rqa_lam", Layer::kIndicators, "the mean RQA laminarity",
                         "Mean RQA LAM", NONE),
    ATLAS_STANDARD_ERROR("rqa_rte", "sample_rqa_rte", Layer::kIndicators,
                         "the mean RQA recurrence-time entropy", "Mean RQA RTE", NATS),
    {"gali_aligned_fraction", ValueType::kFloat64, Extent::kCell, 1, Layer::kGali, "1",
     "fraction of samples aligned by GALI", "",
     "Share of the ok samples whose GALI_k fell below indicators.gali_threshold by T "
     "(sample_gali_aligned = 1): GALI's chaotic fraction.",
     kNoFlags, kNotSkewed, ATLAS_FRACTION_PLOT("GALI aligned fraction", "gali_aligned_fraction")},
    {"gali_alignment_time_mean", ValueType::kFloat64, Extent::kCell, 1, Layer::kGali, "1",
     "mean GALI alignment time", "",
     "Mean of sample_gali_alignment_time" ATLAS_OK_SAMPLES ": short for chaotic ensembles, T "
     "for regular ones." ATLAS_UNIT_TIME,
     kNoFlags, kNotSkewed,
     ColumnPlot{
         .title = "GALI alignment time", .label = "mean alignment time", .unit = ATLAS_LABEL_TIME}},
    ATLAS_WILSON("gali_aligned_fraction", Layer::kGali, "the GALI aligned fraction",
                 "GALI fraction"),
    ATLAS_STANDARD_ERROR("gali_alignment_time_mean", "sample_gali_alignment_time", Layer::kGali,
                         "the mean GALI alignment time", "GALI time", TIME),
    {"ofli_mean", ValueType::kFloat64, Extent::kCell, 1, Layer::kOfli, "1",
     "mean orthogonal fast Lyapunov indicator", "",
     "Mean of sample_ofli" ATLAS_OK_SAMPLES ". Like fli_mean it has no threshold, so no "
     "fraction: read it against the cell's neighbours and fli_mean.",
     kNoFlags, kNotSkewed, ColumnPlot{.title = "Orthogonal FLI", .label = "mean OFLI"}},
    ATLAS_SPREAD("ofli", "sample_ofli", Layer::kOfli, "the orthogonal fast Lyapunov indicator",
                 "OFLI", NONE),
    ATLAS_BOOTSTRAP("ofli_mean", "sample_ofli", Layer::kOfli, "the mean OFLI", "Mean OFLI", NONE),
    // --- Over a body's energy slices (only with an energy axis), from each
    // slice's chaotic_fraction and its Wilson bounds (sweep/evaluation/onset.h).
    {"onset_energy", ValueType::kFloat64, Extent::kCellOverEnergy, 1, Layer::kEnergy, "1",
     "chaos-onset energy h_c", "",
     "The lowest energy h at which chaotic_fraction_lower exceeds analysis.onset_fraction: "
     "between the first slice k where it does and slice k - 1, h_c = h_(k-1) + (f0 - "
     "L_(k-1)) (h_k - h_(k-1)) / (L_k - L_(k-1)), L the lower Wilson bound and f0 = "
     "analysis.onset_fraction (so h_c is where chaos is established at 95 %). onset_status "
     "says whether it is at the lowest slice or never. Missing where the indicators are "
     "off." ATLAS_UNIT_ENERGY,
     kNoFlags, kNotSkewed,
     ColumnPlot{.title = "Chaos-onset energy",
                .label = "onset energy",
                .unit = ATLAS_LABEL_ENERGY,
                .failed_label = "no onset: chaos established at no slice",
                .blowup_by = "onset_blowup_slices"}},
    {"onset_energy_lower", ValueType::kFloat64, Extent::kCellOverEnergy, 1, Layer::kEnergy, "1",
     "lowest energy of the onset's 95 % interval", "",
     "The same interpolation on chaotic_fraction_upper: the lowest h at which the upper Wilson "
     "bound exceeds analysis.onset_fraction. Below it the fraction is below f0 at 95 %; the "
     "onset's interval is [onset_energy_lower, onset_energy], the slices between straddling "
     "the threshold. The lowest slice's energy where the upper bound exceeds f0 there "
     "already; missing where onset_energy is." ATLAS_UNIT_ENERGY,
     kNoFlags, kNotSkewed,
     ColumnPlot{.title = "Chaos onset, lowest energy",
                .label = "lowest onset energy",
                .unit = ATLAS_LABEL_ENERGY,
                .failed_label = "no onset: chaos established at no slice",
                .blowup_by = "onset_blowup_slices"}},
    {"onset_status", ValueType::kCategory, Extent::kCellOverEnergy, 1, Layer::kEnergy, "",
     "where the chaos onset lies", "", "Whether onset_energy was found between two slices.",
     kOnsetFlags},
    {"peak_chaos_energy", ValueType::kFloat64, Extent::kCellOverEnergy, 1, Layer::kEnergy, "1",
     "energy of maximal chaos", "",
     "The energy h of the slice with the largest chaotic_fraction (the lowest such slice on a "
     "tie). Missing where the indicators are off." ATLAS_UNIT_ENERGY,
     kNoFlags, kNotSkewed,
     ColumnPlot{.title = "Energy of maximal chaos",
                .label = "h",
                .unit = ATLAS_LABEL_ENERGY,
                .blowup_by = "blowup_slices"}},
    {"peak_chaotic_fraction", ValueType::kFloat64, Extent::kCellOverEnergy, 1, Layer::kEnergy, "1",
     "largest chaotic fraction over the energy axis", "",
     "The largest chaotic_fraction of the body's slices, at peak_chaos_energy.", kNoFlags,
     kNotSkewed,
     ColumnPlot{.title = "Largest chaotic fraction",
                .label = "max over h of the chaotic fraction",
                .values = LayerValues::kFraction,
                .unit_range = true,
                .blowup_by = "blowup_slices"}},
    {"onset_blowup_slices", ValueType::kInt32, Extent::kCellOverEnergy, 1, Layer::kEnergy, "1",
     "slices with a blow-up under the chaos onset", "",
     "Of the slices onset_energy rests on (those up to the first whose chaotic_fraction_lower "
     "exceeds analysis.onset_fraction, all of them where the onset is never), the number with a "
     "sample that blew up (n_blowup > 0: its energy drift exceeded "
     "integration.blowup_energy_drift). Such a slice's fraction is over the samples left, so "
     "the onset may lie elsewhere: the onset maps hatch these cells. Missing where the "
     "indicators are off.",
     kNoFlags, kNotSkewed,
     ColumnPlot{.title = "Blown-up slices under the onset", .label = "slices with a blow-up"}},
    {"blowup_slices", ValueType::kInt32, Extent::kCellOverEnergy, 1, Layer::kEnergy, "1",
     "slices with a blow-up", "",
     "The number of the body's slices with a sample that blew up (n_blowup > 0). The peak "
     "rests on every slice: the peak maps hatch the cells where this is not 0.",
     kNoFlags, kNotSkewed,
     ColumnPlot{.title = "Slices with a blow-up", .label = "slices with a blow-up"}},
    // --- Per sample of the ensemble (atlas.nc only).
    {"omega_0", ValueType::kFloat64, Extent::kSample, 3, Layer::kEnsemble, "1",
     "initial angular velocity", "",
     "Omega(0) in the body frame, with H = h: drawn by the sampler "
     "ensemble.measure (the microcanonical one by default: I^(1/2) Omega(0) / sqrt(2(h + <mu, "
     "Gamma>)) uniform on S^2) from Philox4x32-10 keyed by (ensemble.seed, i, j, "
     "sample)." ATLAS_UNIT_RATE},
    {"gamma_0", ValueType::kFloat64, Extent::kSample, 3, Layer::kEnsemble, "1",
     "initial direction of the field", "",
     "Gamma(0) in the body frame, |Gamma(0)| = 1, drawn by the sampler ensemble.measure (the "
     "microcanonical one by default: density proportional to sqrt(h + <mu, Gamma>) on S^2). "
     "`atlas orbit --config DIR/config.toml` from (omega_0, gamma_0) repeats the sample's "
     "orbit and its values bit for bit."},
    {"sample_mle", ValueType::kFloat64, Extent::kSample, 1, Layer::kIndicators, "1",
     "maximal Lyapunov exponent", "",
     "Benettin's estimate on the integrator's exact tangent map: one tangent vector, "
     "delta(0) = (1, ..., 1)/sqrt(6), renormalised every tau = "
     "indicators.renormalization_interval; "
     "mle = (1/(T - t_tr)) sum_k ln|delta_k| over the renormalisations after the transient "
     "t_tr = indicators.transient, T = integration.time. It decays like ln T / T on regular "
     "orbits." ATLAS_UNIT_RATE,
     kNoFlags, kSkewed},
    {"sample_fli", ValueType::kFloat64, Extent::kSample, 1, Layer::kIndicators, "1",
     "fast Lyapunov indicator", "",
     "FLI of Froeschle, Lega and Gonczi (1997): sup over the accepted steps t <= T of "
     "ln|delta(t)| for the same tangent vector, |delta(0)| = 1, from t = 0 (no transient): "
     "about mle T on chaotic orbits, ln T on regular ones.",
     kNoFlags, kSkewed},
    {"sample_megno", ValueType::kFloat64, Extent::kSample, 1, Layer::kIndicators, "1",
     "mean exponential growth of nearby orbits", "",
     "The time-averaged MEGNO <Y>(T) of Cincotta and Simo (2000), t from 0, L = ln|delta|: "
     "Y(t) = (2/t) int_0^t s dL(s), <Y>(T) = (1/T) int_0^T Y(s) ds, integrated over the "
     "accepted steps by the two-point Hermite rule (L and its rate L' = <delta, delta'>/|delta|^2 "
     "at both ends of each step), fourth order for any step sequence, so adaptive steps carry "
     "no bias. Tends to 2 on quasi-periodic orbits, 0 on stable isochronous periodic ones, "
     "grows like mle T / 2 on chaotic ones.",
     kNoFlags, kSkewed},
    {"sample_rqa_det", ValueType::kFloat64, Extent::kSample, 1, Layer::kIndicators, "1",
     "RQA determinism", "",
     "Recurrence quantification (Marwan et al., Phys. Rep. 438, 2007) of the states (Omega, "
     "Gamma) in R^6 sampled every indicators.rqa_sample_interval (rounded to whole steps) over "
     "[0, T]: R_ij = 1 where |x_i - x_j| <= eps (Euclidean), pairs with |i - j| < w left out "
     "(w = indicators.rqa_theiler), eps the smallest distance giving the recurrence rate "
     "indicators.rqa_recurrence_rate. DET = sum_{l>=l_min} l P(l) / sum_{l>=1} l P(l), P the "
     "histogram of diagonal line lengths, l_min = indicators.rqa_min_diagonal (0 without "
     "recurrences)."},
    {"sample_rqa_lam", ValueType::kFloat64, Extent::kSample, 1, Layer::kIndicators, "1",
     "RQA laminarity", "",
     "LAM = sum_{v>=v_min} v P(v) / sum_{v>=1} v P(v) over the vertical lines of the same "
     "recurrence matrix, v_min = indicators.rqa_min_vertical."},
    {"sample_rqa_rte", ValueType::kFloat64, Extent::kSample, 1, Layer::kIndicators, "1",
     "RQA recurrence-time entropy", "",
     "RTE = -sum_{t>=t_min} p(t) ln p(t), in nats, p(t) = W(t) / sum_{t>=t_min} W(t), W the "
     "histogram of the white vertical lines of the same recurrence matrix (the runs of "
     "non-recurrent pairs of a column between two recurrences on one side of the Theiler "
     "window: times to return to the eps-ball), t_min = indicators.rqa_min_white (0 without "
     "such lines). Few distinct return times, a quasi-periodic orbit, give a low value; a "
     "broad spread, a chaotic one, a high value."},
    {"sample_gali", ValueType::kFloat64, Extent::kSample, 1, Layer::kGali, "1",
     "generalised alignment index GALI_k at T", "",
     "GALI_k of Skokos, Bountis and Antonopoulos (Physica D 231, 2007), k = indicators.gali_k: "
     "the volume spanned by k unit deviation vectors started orthonormal on the symplectic "
     "leaf's tangent space and carried by the same tangent map, normalised every tau. On the "
     "leaf (2 degrees of freedom) chaotic orbits give GALI_2 ~ t exp(-mle t), regular ones "
     "GALI_2 ~ const, GALI_3 ~ t^-2, GALI_4 ~ t^-4. Near 1e-16 it is at round-off."},
    {"sample_gali_alignment_time", ValueType::kFloat64, Extent::kSample, 1, Layer::kGali, "1",
     "GALI alignment time", "",
     "The first renormalisation time at which GALI_k < indicators.gali_threshold, or T if it "
     "never fell below (ChaosTools' convention: the last time of its series). T itself is "
     "ambiguous: sample_gali_aligned tells." ATLAS_UNIT_TIME},
    {"sample_gali_aligned", ValueType::kInt32, Extent::kSample, 1, Layer::kGali, "1",
     "GALI aligned", "",
     "1 if GALI_k fell below indicators.gali_threshold at a renormalisation t < T or at the "
     "end of the orbit, t = T (then sample_gali_alignment_time is T, as for a sample never "
     "aligned), else 0; it stays 1 if GALI_k rises again afterwards. gali_aligned_fraction "
     "counts these."},
    {"sample_ofli", ValueType::kFloat64, Extent::kSample, 1, Layer::kOfli, "1",
     "orthogonal fast Lyapunov indicator", "",
     "OFLI of Fouchard, Lega, Froeschle and Froeschle (Celest. Mech. Dyn. Astron. 83, 2002), as "
     "`atlas orbit --indicators ofli` computes it: sup over the accepted steps t <= T of "
     "ln|delta_perp(t)|, delta_perp = delta - (<delta, f>/<f, f>) f the part across the flow f "
     "of a tangent vector of its own, started across the flow (e_k less its part along f, "
     "normalised, k the component of least |f_k(x0)|: OFLI(0) = 0) and renormalised every "
     "tau = indicators.renormalization_interval, from t = 0 (no transient). Without the "
     "tangent vector's drift along the flow it stays bounded on periodic orbits, grows like "
     "ln t on quasi-periodic ones and like mle t on chaotic ones. There is no threshold.",
     kNoFlags, kSkewed},
    {"sample_energy_drift", ValueType::kFloat64, Extent::kSample, 1, Layer::kEnsemble, "1",
     "energy drift of the orbit", "",
     "max over the accepted steps of |H(t) - H(0)|, H = <I Omega, Omega>/2 - <mu, Gamma>: the "
     "integration error (present for blown-up samples too: it is the evidence)." ATLAS_UNIT_ENERGY},
    {"sample_status", ValueType::kCategory, Extent::kSample, 1, Layer::kEnsemble, "",
     "sample status", "status_flag", "What became of the sample.", kSampleStatusFlags},
};

#undef ATLAS_STANDARD_ERROR
#undef ATLAS_STANDARD_ERROR_OF
#undef ATLAS_BOOTSTRAP
#undef ATLAS_BOOTSTRAP_UPPER
#undef ATLAS_BOOTSTRAP_LOWER
#undef ATLAS_WILSON
#undef ATLAS_WILSON_UPPER
#undef ATLAS_WILSON_LOWER
#undef ATLAS_CELL_COLUMN
#undef ATLAS_SPREAD
#undef ATLAS_SPREAD_PLOT
#undef ATLAS_BOUND_PLOT
#undef ATLAS_FRACTION_PLOT
#undef ATLAS_QUANTILE
#undef ATLAS_STD
#undef ATLAS_OK_SAMPLES
#undef ATLAS_UNIT_NONE
#undef ATLAS_UNIT_NATS
#undef ATLAS_UNIT_ENERGY
#undef ATLAS_UNIT_TIME
#undef ATLAS_UNIT_RATE
#undef ATLAS_LABEL_NONE
#undef ATLAS_LABEL_NATS
#undef ATLAS_LABEL_ENERGY
#undef ATLAS_LABEL_TIME
#undef ATLAS_LABEL_RATE

inline constexpr int kResultColumnCount = static_cast<int>(std::size(kResultColumns));

// A column of kResultColumns, by its index.
struct ColumnId {
  int index;
  constexpr const ColumnDescriptor& descriptor() const { return kResultColumns[index]; }
};

// The column called `name`; a name not in the table is a compile error.
consteval ColumnId Col(std::string_view name) {
  for (int k = 0; k < kResultColumnCount; ++k) {
    if (kResultColumns[k].name == name) return ColumnId{k};
  }
  throw "no such column in kResultColumns";
}

// The column called `name` at run time (a name read from a file or a
// config); nullopt if the table has none.
std::optional<ColumnId> FindColumn(std::string_view name);

// The columns a result holds: those of every layer that is not opt-in, and
// those of the opt-in layers it computed (sweep/config/cell_setup.h ResultColumnsOf gives
// a config's). The default, no opt-in layer, is the default atlas's.
class ResultColumns {
 public:
  constexpr ResultColumns() = default;
  // With every opt-in layer: every column of the table.
  static constexpr ResultColumns All() {
    ResultColumns all;
    for (const LayerInfo& row : kLayerTable) all.Add(row.layer);
    return all;
  }
  // With the columns of `layer` (a layer that is not opt-in has them anyway).
  constexpr ResultColumns& Add(Layer layer) {
    if (IsOptIn(layer)) opt_in_ |= Bit(layer);
    return *this;
  }
  constexpr bool Has(Layer layer) const { return !IsOptIn(layer) || (opt_in_ & Bit(layer)) != 0; }
  constexpr bool Has(const ColumnDescriptor& c) const { return Has(c.layer); }
  constexpr bool Has(ColumnId column) const { return Has(column.descriptor()); }
  constexpr bool operator==(const ResultColumns&) const = default;

 private:
  static constexpr unsigned Bit(Layer layer) { return 1u << static_cast<unsigned>(layer); }
  unsigned opt_in_ = 0;  // the opt-in layers held, a bit each
};

// The atlas draws a column as a layer (figures/atlas_figure.h) exactly when
// its row is a per-cell number: Extent::kCell and kFloat64 or kInt32, each
// component its own layer named as its CSV column (ricci_1). Nothing else
// is: the indices and coordinates (panel, i, j, mu, x, y) are not per cell,
// regime and status are text in atlas.csv (the regimes are drawn on every
// panel as its integrable loci), and per-sample columns are in atlas.nc only.
constexpr bool IsDrawable(const ColumnDescriptor& c) {
  return (c.extent == Extent::kCell || c.extent == Extent::kCellOverEnergy) &&
         (c.type == ValueType::kFloat64 || c.type == ValueType::kInt32);
}

struct DrawableLayer {
  std::string name;  // the CSV column: the row's name, or name_1… by component
  ColumnId column;
  int component = 0;
  // The row's plot, kContinuous read as kInteger for an int32 column.
  LayerValues values() const;
  // The panel's title and the colour bar's label with its unit, from the row.
  std::string Title() const;
  std::string ColourBarLabel() const;
};

// Every drawable layer, in table order.
std::vector<DrawableLayer> DrawableLayers();
// The drawable layer called `name`; else nullopt and, in *why, one line that
// says what the column is (if the schema has it) and lists the drawable ones.
std::optional<DrawableLayer> FindDrawableLayer(std::string_view name, std::string* why);

// Storage: the values of one cell are `cell slots` (per-panel and per-cell
// columns, each component a slot, in table order) and `sample slots` per
// sample (per-sample columns likewise).
constexpr bool IsPerSample(const ColumnDescriptor& c) { return c.extent == Extent::kSample; }
constexpr int SlotOf(ColumnId column) {
  int slot = 0;
  const bool per_sample = IsPerSample(column.descriptor());
  for (int k = 0; k < column.index; ++k) {
    if (IsPerSample(kResultColumns[k]) == per_sample) slot += kResultColumns[k].components;
  }
  return slot;
}
constexpr int CountSlots(bool per_sample) {
  int slots = 0;
  for (const ColumnDescriptor& c : kResultColumns) {
    if (IsPerSample(c) == per_sample) slots += c.components;
  }
  return slots;
}
inline constexpr int kCellSlots = CountSlots(false);
inline constexpr int kSampleSlots = CountSlots(true);

// On disk (tiles, netCDF) a missing int32 is NC_FILL_INT.
inline constexpr std::int32_t kMissingInt32 = -2147483647;

// The typed values of one cell: its per-cell columns and, for each sample of
// its ensemble, the per-sample ones. Every value starts missing (NaN). Every
// column has its slot; `columns` says which of them the cell's result holds
// (the CSV row and the tile's bytes have those only), so the columns of an
// opt-in layer not computed stay missing and are written nowhere.
class CellResult {
 public:
  explicit CellResult(int samples = 0, ResultColumns columns = {});

  int samples() const { return samples_; }
  const ResultColumns& columns() const { return columns_; }
  // Per-panel and per-cell columns; per-sample ones throw std::logic_error.
  double Get(ColumnId column, int component = 0) const;
  void Set(ColumnId column, double value) { Set(column, 0, value); }
  void Set(ColumnId column, int component, double value);
  // Per-sample columns of sample s.
  double GetSample(ColumnId column, int sample, int component = 0) const;
  void SetSample(ColumnId column, int sample, double value) { SetSample(column, sample, 0, value); }
  void SetSample(ColumnId column, int sample, int component, double value);
  // The cell's name, from its panel, i and j columns (which must be set) and,
  // with an energy axis, its energy_index.
  CellKey key() const;

  // The raw slots, for the codecs.
  std::span<double> cell_slots() { return cell_; }
  std::span<const double> cell_slots() const { return cell_; }
  std::span<double> sample_slots() { return sample_; }
  std::span<const double> sample_slots() const { return sample_; }

 private:
  std::size_t CellIndex(ColumnId column, int component) const;
  std::size_t SampleIndex(ColumnId column, int sample, int component) const;
  int samples_ = 0;
  ResultColumns columns_;
  std::vector<double> cell_;    // kCellSlots
  std::vector<double> sample_;  // samples × kSampleSlots, sample-major
};

// The code of a category's meaning (e.g. "kovalevskaya"); throws
// std::logic_error for a meaning the column does not list.
int CategoryCode(ColumnId column, std::string_view meaning);
// The meaning of a code, or "" if the column has none such.
std::string_view CategoryMeaning(ColumnId column, double code);
// The bit of a flag-mask meaning ("blowup" → 16); throws for an unknown one.
int FlagBit(ColumnId column, std::string_view meaning);
// True where `status` (a value of the status column) has the bit of `meaning`.
bool HasFlag(double status, std::string_view meaning);

// FNV-1a 64 of the name, type, extent and components of every column of
// `columns`: tiles and results of another schema, or with other columns, are
// never mixed in.
std::uint64_t SchemaDigest(const ResultColumns& columns = {});

// The reference page of the output (docs/output-columns.md).
std::string SchemaMarkdown();

// A column's component as atlas.csv and the layers name it: the column's
// name, or name_1…name_3 for a 3-component one.
std::string ComponentName(const ColumnDescriptor& c, int component);

std::string_view ValueTypeName(ValueType type);
std::string_view ExtentName(Extent extent);
std::string_view LayerName(Layer layer);

}  // namespace atlas

#endif  // ATLAS_SWEEP_CONFIG_RESULT_SCHEMA_H_
