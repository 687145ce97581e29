// The sweep's configuration: a TOML file with the keys of `atlas run`
// (grid, ensemble, integration, indicators, balance, layers, sweep), each
// documented in data/config.md beside the default config data/default.toml
// (which is compiled into the binary).
//
// Every key has a default; a file sets any subset, `--set key=value`
// overrides any key after the file. Unknown keys, wrong types and values out
// of range are errors that name the file, the line and the key:
//
//   atlas::SweepConfig config;
//   std::string error;
//   if (!atlas::LoadSweepConfig(text, "mine.toml", {"grid.nx=16"}, &config, &error))
//     std::fprintf(stderr, "%s\n", error.c_str());
//   // error: "mine.toml:3: key 'grid.ny': must be at least 1, got 0"
//
// The canonical text (CanonicalToml) lists every key with its resolved value
// in a fixed order, doubles printed to round-trip; its hash identifies the
// run, so that tiles of another configuration are never mixed in.
#ifndef ATLAS_SWEEP_CONFIG_CONFIG_H_
#define ATLAS_SWEEP_CONFIG_CONFIG_H_

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/energy_surface_sampler.h"
#include "core/integrator.h"
#include "core/model.h"
#include "figure_spec/figure_formats.h"
#include "sweep/config/energy_axis.h"

namespace atlas {

// The layers drawn unless render.layers says otherwise (any drawable column
// of the result schema can be: DrawableLayers() in sweep/config/result_schema.h).
// The colour maps and formats render.colormaps and render.formats name are
// figure_spec/'s (colormaps.h, figure_formats.h).
std::vector<std::string> DefaultLayers();

// [render] — how the figures are drawn (figures/atlas_figure.h). These keys
// change no result: they are left out of the config hash, so a finished
// result can be redrawn with other settings (`atlas render DIR --set ...`).
struct RenderSettings {
  std::string width = "7in";  // the figure's width with its unit: in, mm, cm or pt
  double width_pt = 504;      // the same in points (1/72 in)
  int dpi = 300;              // of the PNGs
  int columns = 3;            // panels per row
  int slice = 0;              // the slice of the energy axis drawn (an index of ensemble.energy)
  std::vector<std::string> layers = DefaultLayers();       // drawn, in this order
  std::vector<std::string> formats = FigureFormatNames();  // written, in this order: all
  std::array<double, 2> percentiles{2, 98};  // robust colour limits of the physical cells
  std::map<std::string, std::pair<double, double>> limits;  // layer → [lo, hi]
  std::map<std::string, std::string> colormaps;             // layer → colour map
};

struct SweepConfig {
  // [grid] — cell centres span the ranges: x_i = x0 + (x1 − x0)·i/(nx − 1).
  std::array<double, 2> x{0.1, 3.0};   // I2/I1
  std::array<double, 2> y{0.05, 2.0};  // I3/I1
  int nx = 30;
  int ny = 40;

  // [body] — I = I1·(1, x, y); one atlas panel per μ.
  double I1 = 1.0;
  std::vector<Vec3> mu{Vec3(1, 0, 0), Vec3(0, 0, 1)};

  // [ensemble] — samples on the energy surface H = h of each slice of the
  // energy axis (sweep/config/energy_axis.h): `energy` holds the slices'
  // values in increasing order, h or, when energy_relative, (h + |μ|)/|μ|.
  int samples = 16;
  std::vector<double> energy{1.5};
  std::optional<EnergyRange> energy_range;  // set when `energy` was given as a range
  bool energy_relative = false;
  std::uint64_t seed = 1;
  // The law of the samples (core/energy_surface_sampler.h, docs/model.md): the flow's
  // invariant measure on the energy surface, on one leaf, or the sampler of
  // old results.
  EnsembleMeasure measure = EnsembleMeasure::kMicrocanonical;
  std::optional<double> area;  // ℓ = ⟨IΩ, Γ⟩ of the leaf measure; set exactly when it is chosen
  // Each slice's orbits in its own time scale τ = √(I_min / (2(h + |μ|)))
  // (TimeScale in sweep/config/cell_setup.h, docs/model.md): the times of
  // [integration] and [indicators] are read in units of τ, and a sample is
  // chaotic where MLE·τ > chaos_threshold. Off: they are in the body's units.
  bool scale_time = false;

  // [integration]
  std::string integrator = "lie_poisson6";  // docs/integrator-study.md
  double dt = 0.05;
  double time = 200.0;
  double rtol = 1e-10;
  double atol = 1e-12;
  // A sample whose |H(t) − h| exceeds this (or whose state stops being
  // finite) has blown up: it is left out of the cell's means and counted in
  // the status.
  double blowup_energy_drift = 0.1;

  // [indicators]
  double renormalization_interval = 1.0;  // τ of Benettin's method
  double transient = 0.0;                 // time discarded before averaging
  double chaos_threshold = 0.1;           // a sample is chaotic where MLE > this
  // RQA: the defaults tell regular from chaotic orbits best (docs/rqa-study.md).
  double rqa_sample_interval = 0.2;   // Δs between the states RQA samples
  double rqa_recurrence_rate = 0.05;  // ε chosen to give this rate
  int rqa_theiler = 5;                // Theiler window, in samples
  int rqa_min_diagonal = 100;         // l_min of det, in samples
  int rqa_min_vertical = 10;          // v_min of lam, in samples
  int rqa_min_white = 20;             // t_min of rte (recurrence times), in samples
  int gali_k = 2;                     // GALI_k of the gali layer: k deviation vectors, 2..4
  double gali_threshold = 1e-12;      // GALI_k below this counts as aligned (chaotic)

  // [analysis] — the layers derived over the energy axis.
  double onset_fraction = 0.1;  // h_c: where the chaotic fraction's lower bound exceeds this

  // [balance]
  int balance_starts = 4;  // Ceres starts cross-checking the Staude count (0 = none)

  // [layers] — each layer of a cell can be switched off.
  bool analytic_layer = true;
  bool balance_layer = true;
  bool indicator_layer = true;
  bool gali_layer = false;  // GALI_k on the indicators' trajectory (needs indicator_layer)
  bool ofli_layer =
      false;  // the orthogonal FLI on the indicators' trajectory (needs indicator_layer)

  // [sweep]
  int tile = 4;  // a tile is tile × tile cells of one panel
  // The most memory one thread of `atlas run` may plan to hold (its tile's
  // cells; the assembly's band of the result, held once the tiles are done,
  // within the threads' budgets together): "auto" (0 bytes here) for the
  // available memory divided by the threads, or a size such as "2GiB". It
  // changes no result: it is left out of the config hash.
  std::string max_memory = "auto";
  double max_memory_bytes = 0;

  // [render]
  RenderSettings render;

  // The number of energy slices, and of cells of the whole sweep
  // (panels × slices × nx × ny).
  int EnergyCount() const { return static_cast<int>(energy.size()); }
  bool HasEnergyAxis() const { return energy.size() > 1; }
  std::int64_t CellCount() const;

  // Cross-key checks (the per-key ranges are checked when a file is read).
  bool IsValid(std::string* error) const;
};

// The largest sweep a config may ask for. Tiles are numbered with ints and
// each is a file in DIR/tiles; cells are rows of atlas.csv; an orbit of more
// steps than kMaxOrbitSteps, or a sweep of more orbit steps than
// kMaxCommandSteps (both core/integrator.h, whose checks SweepConfig uses),
// is a typo in dt, time or samples, not a plan: a step of the default
// integrator with its tangent vector costs 1–2 µs (`atlas plan`), so 10¹⁴
// steps are 3–6 CPU-years, 4000 times the publication atlas
// (data/publication.toml, 2.4·10¹⁰ steps).
inline constexpr std::int64_t kMaxSweepTiles = std::int64_t{1} << 24;
inline constexpr std::int64_t kMaxSweepCells = (std::int64_t{1} << 31) - 1;
// The most samples of one cell's ensemble (and of one `atlas section`).
inline constexpr int kMaxSamples = 1 << 20;
// A config is a few hundred bytes; more than this is not one.
inline constexpr std::int64_t kMaxConfigBytes = 1 << 20;

// Parses `text` (named `source` in errors), applies the overrides
// ("key=value", value in TOML syntax; a bare word is taken as a string) and
// validates. False with a one-line error naming source, line and key.
bool LoadSweepConfig(std::string_view text, std::string_view source,
                     const std::vector<std::string>& overrides, SweepConfig* config,
                     std::string* error);

// Reads the file at `path` (empty: the embedded default config, named
// "(embedded default)" in errors and manifests), then as LoadSweepConfig.
// `source` receives the name used. Only a regular file of at most
// kMaxConfigBytes is read (not a directory, FIFO or device).
bool LoadSweepConfigFile(const std::string& path, const std::vector<std::string>& overrides,
                         SweepConfig* config, std::string* source, std::string* error);

// The default config (data/default.toml), embedded at build time.
std::string_view DefaultConfigText();

// Every key = resolved value, one per line, fixed order; parses back to the
// same config.
std::string CanonicalToml(const SweepConfig& config);

// FNV-1a 64 of CanonicalToml without the [render] table: the identity of
// the run's results.
std::uint64_t ConfigHash(const SweepConfig& config);

// The dotted names of every key, in canonical order.
std::vector<std::string> ConfigKeys();

}  // namespace atlas

#endif  // ATLAS_SWEEP_CONFIG_CONFIG_H_
