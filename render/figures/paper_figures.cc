#include "figures/paper_figures.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "core/milnor.h"
#include "draw/render_error.h"
#include "figures/atlas_figure.h"
#include "figures/integrable_overlays.h"
#include "figures/provenance.h"
#include "files/owned_files.h"
#include "sweep/results/run_directory.h"

namespace atlas {

std::string FormatFraction(double c) {
  if (c == 0) return "0";
  for (int q = 1; q <= 64; ++q) {
    const double p = std::round(c * q);
    if (std::abs(c * q - p) <= 1e-12 * q) {
      const std::string sign = p < 0 ? "\u2212" : "";
      const long numerator = std::lround(std::abs(p));
      return q == 1 ? sign + std::to_string(numerator)
                    : sign + std::to_string(numerator) + "/" + std::to_string(q);
    }
  }
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", c);
  return text;
}

namespace {

// The fraction as LaTeX: \tfrac{1}{2}, -\tfrac{3}{4}, 2.
std::string LatexFraction(double c) {
  std::string text = FormatFraction(c);
  std::string sign;
  if (text.rfind("\u2212", 0) == 0) {
    sign = "-";
    text = text.substr(3);
  }
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) return sign + text;
  return sign + "\\tfrac{" + text.substr(0, slash) + "}{" + text.substr(slash + 1) + "}";
}

// The K_geo coefficients ((I2−I3)/I1, (I3−I1)/I2, (I1−I2)/I3) in physical units.
Vec3 KGeoCoefficients(const Vec3& I) {
  return Vec3((I[1] - I[2]) / I[0], (I[2] - I[0]) / I[1], (I[0] - I[1]) / I[2]);
}

// For I1 = I2 the field is c(ω2ω3, −ω1ω3, 0) with c = 1 − I3/I1.
void SymmetricKGeo(const Vec3& I, RegimeRow* row) {
  const Vec3 a = KGeoCoefficients(I);
  const double c = a[0];  // = −a[1] when I1 = I2, and a[2] = 0
  if (c == 0) {
    row->kgeo_text = "0 (K_geo \u2261 0)";
    row->kgeo_latex = "$0$ ($K_{\\mathrm{geo}}\\equiv 0$)";
    return;
  }
  row->kgeo_text =
      FormatFraction(c) + "\u00b7(\u03c9\u2082\u03c9\u2083, \u2212\u03c9\u2081\u03c9\u2083, 0)";
  row->kgeo_latex =
      std::string("$") + LatexFraction(c) + "\\,(\\omega_2\\omega_3,\\,-\\omega_1\\omega_3,\\,0)$";
}

std::string Signature(const Vec3& inertia) { return ComputeMilnorCurvature(inertia).signature; }

std::string Ratios(const Vec3& I) {
  return std::string("(") + FormatFraction(I[1] / I[0]) + ", " + FormatFraction(I[2] / I[0]) + ")";
}

// Markdown and LaTeX differ only in a few symbols.
std::string ToLatexText(std::string text) {
  const std::pair<const char*, const char*> replacements[] = {
      {"\u2212", "$-$"},
      {"\u03bc", "$\\mu$"},
      {"\u2225", "$\\parallel$"},
      {"\u22a5", "$\\perp$"},
      {"\u27e8", "$\\langle$"},
      {"\u27e9", "$\\rangle$"},
      {"\u0393", "$\\Gamma$"},
      {"\u03a9", "$\\Omega$"},
      {"\u2081", "$_1$"},
      {"\u2082", "$_2$"},
      {"\u2083", "$_3$"},
      {"\u2013", "--"},
      {"\u2192", "$\\to$"},
      {"\u2260", "$\\neq$"},
      {"\u2264", "$\\le$"},
      {"<", "$<$"},
      {">", "$>$"},
      {"\u03c9", "$\\omega$"},
      {"\u00a7", "\\S{}"},
      {"\u2019", "'"},
  };
  for (const auto& [from, to] : replacements) {
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
      text.replace(at, std::string(from).size(), to);
      at += std::string(to).size();
    }
  }
  return text;
}

}  // namespace

std::vector<RegimeRow> TableA7() {
  std::vector<RegimeRow> rows;
  {
    RegimeRow r{.regime = "Spherical",
                .pattern_text = "I\u2081 = I\u2082 = I\u2083",
                .pattern_latex = "$I_1=I_2=I_3$",
                .inertia = Vec3(1, 1, 1)};
    SymmetricKGeo(r.inertia, &r);
    r.signature = Signature(r.inertia);
    r.integrable = "for every \u03bc (symmetric about the axis of \u03bc)";
    rows.push_back(r);
  }
  {
    // A family: its signature changes along it, so three bodies are shown.
    RegimeRow r{.regime = "Lagrange",
                .pattern_text = "I\u2081 = I\u2082 \u2260 I\u2083",
                .pattern_latex = "$I_1=I_2\\neq I_3$",
                .inertia = Vec3(1, 1, 1.5)};
    r.ratios = "(1, I\u2083/I\u2081)";
    r.kgeo_text =
        "(1 \u2212 I\u2083/I\u2081)\u00b7(\u03c9\u2082\u03c9\u2083, "
        "\u2212\u03c9\u2081\u03c9\u2083, 0)";
    r.kgeo_latex = "$(1-I_3/I_1)\\,(\\omega_2\\omega_3,\\,-\\omega_1\\omega_3,\\,0)$";
    r.signature = Signature(Vec3(1, 1, 1.5)) + " for I\u2083 < 2I\u2081, " +
                  Signature(Vec3(1, 1, 2)) + " at I\u2083 = 2I\u2081, " + Signature(Vec3(1, 1, 3)) +
                  " for I\u2083 > 2I\u2081";
    r.integrable = "when \u03bc \u2225 e\u2083 (\u03c9\u2083 conserved)";
    rows.push_back(r);
  }
  {
    RegimeRow r{.regime = "Kovalevskaya = (2,2,1)",
                .pattern_text = "I\u2081 = I\u2082 = 2I\u2083",
                .pattern_latex = "$I_1=I_2=2I_3$",
                .inertia = Vec3(2, 2, 1)};
    SymmetricKGeo(r.inertia, &r);
    r.signature = Signature(r.inertia);
    r.integrable =
        "when \u03bc \u22a5 e\u2083 (Kovalevskaya\u2019s integral); pure precession only on the "
        "Staude rotations";
    rows.push_back(r);
  }
  {
    RegimeRow r{.regime = "Goryachev\u2013Chaplygin",
                .pattern_text = "I\u2081 = I\u2082 = 4I\u2083",
                .pattern_latex = "$I_1=I_2=4I_3$",
                .inertia = Vec3(4, 4, 1)};
    SymmetricKGeo(r.inertia, &r);
    r.signature = Signature(r.inertia);
    r.integrable = "when \u03bc \u22a5 e\u2083, on the level \u27e8I\u03a9, \u0393\u27e9 = 0 only";
    rows.push_back(r);
  }
  {
    RegimeRow r{.regime = "Generic anisotropic",
                .pattern_text = "I\u2081, I\u2082, I\u2083 distinct",
                .pattern_latex = "$I_1,I_2,I_3$ distinct",
                .inertia = Vec3(1, 1.5, 0.8)};
    r.ratios = "(x, y)";
    r.kgeo_text =
        "((I\u2082\u2212I\u2083)/I\u2081 \u03c9\u2082\u03c9\u2083, (I\u2083\u2212I\u2081)/I\u2082 "
        "\u03c9\u2083\u03c9\u2081, (I\u2081\u2212I\u2082)/I\u2083 \u03c9\u2081\u03c9\u2082)";
    r.kgeo_latex =
        "$(\\tfrac{I_2-I_3}{I_1}\\omega_2\\omega_3,\\,\\tfrac{I_3-I_1}{I_2}\\omega_3\\omega_1,\\,"
        "\\tfrac{I_1-I_2}{I_3}\\omega_1\\omega_2)$";
    // Inside the physical region, on its boundary (I2 = I1 + I3), outside.
    r.signature = Signature(Vec3(1, 1.5, 0.8)) + " physical, " + Signature(Vec3(1, 1.5, 0.5)) +
                  " on the boundary, " + Signature(Vec3(1, 2.5, 0.5)) + " non-physical";
    r.integrable = "only for \u03bc = 0 (Euler)";
    rows.push_back(r);
  }
  for (RegimeRow& r : rows) {
    if (r.ratios.empty()) r.ratios = Ratios(r.inertia);
  }
  return rows;
}

std::string TableA7Markdown() {
  std::string out =
      "| Regime | Inertia pattern | (I\u2082/I\u2081, I\u2083/I\u2081) | K_geo (physical units) | "
      "Milnor Ricci signature | Integrable |\n"
      "|---|---|---|---|---|---|\n";
  for (const RegimeRow& r : TableA7()) {
    out += "| " + r.regime + " | " + r.pattern_text + " | " + r.ratios + " | " + r.kgeo_text +
           " | " + r.signature + " | " + r.integrable + " |\n";
  }
  out +=
      "\nK_geo in physical units, not the paper\u2019s normalised coefficients. "
      "Signatures from Milnor\u2019s principal Ricci curvatures, signs in descending order. "
      "The paper\u2019s (2,2,1) row is the Kovalevskaya body (I\u2081:I\u2082:I\u2083 = 2:2:1).\n";
  return out;
}

std::string TableA7Latex() {
  std::string out =
      "\\begin{tabular}{llllll}\n\\hline\n"
      "Regime & Inertia pattern & $(I_2/I_1, I_3/I_1)$ & $K_{\\mathrm{geo}}$ (physical) & "
      "Ricci signature & Integrable \\\\\n\\hline\n";
  for (const RegimeRow& r : TableA7()) {
    out += ToLatexText(r.regime) + " & " + r.pattern_latex + " & " + ToLatexText(r.ratios) + " & " +
           r.kgeo_latex + " & " + ToLatexText(r.signature) + " & " + ToLatexText(r.integrable) +
           " \\\\\n";
  }
  out += "\\hline\n\\end{tabular}\n";
  return out;
}

void WriteTableA7(const std::filesystem::path& dir) {
  WriteRenderedFile(dir / "table_a7.md", TableA7Markdown());
  WriteRenderedFile(dir / "table_a7.tex", TableA7Latex());
}

PanelFigure DrawFigure1(const std::shared_ptr<const Font>& font, const ScalarField* mle, double I1,
                        const Vec3& mu, double width_pt) {
  PanelSpec spec;
  spec.colourbar_label = "mean MLE \u27e8\u03bb\u27e9 (t\u2080\u207b\u00b9)";
  spec.overlays = IntegrableOverlays(I1, mu);
  spec.guides = {{0.5, "I\u2083 = I\u2081/2"}, {0.25, "I\u2083 = I\u2081/4"}};
  spec.region_label = "generic anisotropic";
  spec.region_x = 2.1;
  spec.region_y = 1.55;
  PanelOptions options;
  options.width = width_pt;
  if (mle != nullptr) {
    spec.title = "Curvature atlas over the computed MLE, " + FormatMu(mu);
    return DrawPanel(font, *mle, spec, options);
  }
  spec.title = "Schematic curvature atlas (no MLE layer), " + FormatMu(mu);
  const ScalarField blank = ScalarField::Filled(60, 40, {0.05, 3.0}, {0.05, 2.0},
                                                std::numeric_limits<double>::quiet_NaN());
  return DrawPanel(font, blank, spec, options);
}

// The small built-in sweep behind Figure 1: one μ in the equatorial plane
// (the Kovalevskaya and Goryachev–Chaplygin points are integrable there),
// a coarse grid and short orbits: about 15 s of CPU on one core.
std::string_view Figure1SweepConfig() {
  return R"(
[grid]
x = [0.05, 3.0]
y = [0.05, 2.0]
nx = 36
ny = 24
[body]
mu = [[1.0, 0.0, 0.0]]
[ensemble]
samples = 3
[integration]
time = 60.0
[layers]
balance = false
)";
}

Figure1Result RegenerateFigure1(const Figure1Options& options) {
  if (!std::filesystem::exists(options.from / kCsvFileName)) {
    throw RenderError("--from: '" + options.from.string() + "' holds no atlas.csv");
  }
  if (options.formats.empty()) throw RenderError("Figure 1: no output format");
  MakeOwnDirectory(options.out_dir);
  Figure1Result result;
  result.source = options.from;
  const std::vector<AtlasPanelData> panels = ReadAtlasResult(result.source);
  const AtlasPanelData& panel = panels.front();
  const auto mle = panel.layers.find("mle_mean");
  if (mle == panel.layers.end()) {
    throw RenderError("--from: '" + result.source.string() + "' has no MLE layer (indicators off)");
  }
  result.mu = panel.mu;
  const AtlasFigureOptions settings = AtlasFigureOptionsFromResult(result.source);
  const auto font = std::make_shared<const Font>();
  result.figure = DrawFigure1(font, &mle->second, settings.I1, panel.mu, options.width_pt);
  FigureFileOptions file;
  file.dpi = options.dpi;
  file.metadata = options.metadata;
  file.metadata.push_back({"Config digest", ConfigDigestOf(result.source)});
  file.metadata.push_back({"Title", "Figure 1 (regenerated)"});
  file.metadata.push_back({"Source", (result.source / kCsvFileName).string()});
  for (FigureFormat format : options.formats) {
    const std::filesystem::path path =
        options.out_dir / ("figure1." + std::string(FigureFormatName(format)));
    WriteFigure(path, result.figure.drawing, file);
    result.written.push_back(path);
  }
  return result;
}

}  // namespace atlas
