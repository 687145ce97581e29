#include "figures/figure_list.h"

#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "draw/render_error.h"
#include "files/digest.h"
#include "files/owned_files.h"
#include "sweep/config/result_schema.h"
#include "sweep/results/result.h"
#include "sweep/results/run_directory.h"

namespace atlas {
namespace fs = std::filesystem;
namespace {

// A record names a few files per layer and panel: it is read to the bound of
// a manifest, far above any.
constexpr std::uint64_t kMaxFigureListBytes = kMaxManifestBytes;

// The panel indices a name may carry: nine digits are below 2³¹, so that
// std::stoi cannot overflow (no config has that many panels).
constexpr std::size_t kMaxPanelDigits = 9;

std::vector<std::string> Strings(const nlohmann::json& json, const char* key) {
  const nlohmann::json& array = json.at(key);
  if (!array.is_array()) throw std::invalid_argument(std::string(key) + " is not an array");
  std::vector<std::string> strings;
  for (const nlohmann::json& item : array) strings.push_back(item.get<std::string>());
  return strings;
}

}  // namespace

std::string PanelFigureName(std::string_view layer, int panel, FigureFormat format) {
  // Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on "literal" + string.
  std::string name = "panels/";
  name += layer;
  name += '_';
  name += std::to_string(panel);
  name += '.';
  name += FigureFormatName(format);
  return name;
}

bool IsRenderedFigureName(std::string_view name) {
  const std::size_t dot = name.rfind('.');
  if (dot == std::string_view::npos) return false;
  const std::optional<FigureFormat> format = ParseFigureFormat(name.substr(dot + 1));
  if (!format) return false;
  if (name == AtlasFigureName(*format)) return true;
  // A panel: the index after the last underscore, then each layer's name for
  // that index compared whole (no other spelling of it is the renderer's).
  const std::string_view stem = name.substr(0, dot);
  const std::size_t underscore = stem.rfind('_');
  if (underscore == std::string_view::npos) return false;
  const std::string_view digits = stem.substr(underscore + 1);
  if (digits.empty() || digits.size() > kMaxPanelDigits ||
      digits.find_first_not_of("0123456789") != std::string_view::npos) {
    return false;
  }
  const int panel = std::stoi(std::string(digits));
  for (const DrawableLayer& layer : DrawableLayers()) {
    if (name == PanelFigureName(layer.name, panel, *format)) return true;
  }
  return false;
}

FigureList ReadFigureList(const fs::path& dir) {
  const std::string path = (dir / kFigureListFile).string();
  InputFile file;
  std::string text, error;
  if (!file.Open(path, &error)) {
    if (file.missing()) return {};
    throw RenderError(error);
  }
  if (!file.ReadAll(kMaxFigureListBytes, &text, &error)) throw RenderError(error);
  // One line naming the file and what is wrong with it, not a JSON library's view of it.
  const auto refused = [&](const char* what) {
    return RenderError(path + ": " + what +
                       "; remove it to render again (the files it lists are then left as they "
                       "are)");
  };
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text);
  } catch (const std::exception&) {
    throw refused("not valid JSON");
  }
  FigureList list;
  try {
    list.layers = Strings(json, "layers");
    list.skipped_layers = Strings(json, "skipped_layers");
    list.formats = Strings(json, "formats");
    list.width_pt = json.at("width_pt").get<double>();
    list.dpi = json.at("dpi").get<double>();
    list.columns = json.at("columns").get<int>();
    const nlohmann::json& files = json.at("files");
    if (!files.is_object()) throw std::invalid_argument("files is not an object");
    for (const auto& [name, entry] : files.items()) {
      const nlohmann::json& bytes = entry.at("bytes");
      if (!bytes.is_number_unsigned()) throw std::invalid_argument("bytes is not a size");
      list.files.push_back(
          {name, bytes.get<std::uint64_t>(), entry.at("fnv1a64").get<std::string>()});
    }
  } catch (const std::exception&) {
    throw refused("not the record of a render's figures");
  }
  return list;
}

RecordedFigure RecordFigure(const fs::path& dir, const std::string& name) {
  const std::string path = (dir / name).string();
  std::uint64_t bytes = 0, digest = 0;
  std::string error;
  if (!DigestFile(path, std::numeric_limits<std::uint64_t>::max() - 1, &bytes, &digest, &error)) {
    throw RenderError("reading back a figure just written: " + error);
  }
  return {name, bytes, Hex64(digest)};
}

void WriteFigureList(const fs::path& dir, const FigureList& list) {
  nlohmann::json files = nlohmann::json::object();
  for (const RecordedFigure& f : list.files) {
    files[f.name] = {{"bytes", f.bytes}, {"fnv1a64", f.fnv1a64}};
  }
  const nlohmann::json json = {{"layers", list.layers},    {"skipped_layers", list.skipped_layers},
                               {"formats", list.formats},  {"width_pt", list.width_pt},
                               {"dpi", list.dpi},          {"columns", list.columns},
                               {"files", std::move(files)}};
  WriteRenderedFile(dir / kFigureListFile, json.dump(2) + "\n");
}

FigureRemoval RemoveReplacedFigures(const fs::path& dir, const FigureList& previous,
                                    const FigureList& current) {
  std::set<std::string> written;
  for (const RecordedFigure& f : current.files) written.insert(f.name);
  // Not through a link into another directory (MakeOwnDirectory refuses one
  // before a render writes, and so does this).
  const bool own_panels = WhyNotOwnDirectory(dir / kPanelsFolderName).empty();
  FigureRemoval removal;
  for (const RecordedFigure& f : previous.files) {
    if (written.contains(f.name) || !IsRenderedFigureName(f.name)) continue;
    if (f.name.find('/') != std::string::npos && !own_panels) continue;
    const fs::path path = dir / f.name;
    std::error_code error;
    const fs::file_status status = fs::symlink_status(path, error);
    if (!fs::exists(status)) continue;  // gone already
    if (fs::is_symlink(status)) {
      removal.kept.push_back({path, "a symbolic link now, not the file the render wrote"});
      continue;
    }
    if (!fs::is_regular_file(status)) {
      removal.kept.push_back({path, "not a regular file now, not the file the render wrote"});
      continue;
    }
    // Read to one byte past its recorded size at most: a longer file differs.
    std::uint64_t bytes = 0, digest = 0;
    std::string unread;
    if (!DigestFile(path.string(), f.bytes, &bytes, &digest, &unread)) {
      removal.kept.push_back({path, "cannot be read to compare it with its record"});
      continue;
    }
    if (bytes != f.bytes || Hex64(digest) != f.fnv1a64) {
      removal.kept.push_back({path, "changed since the render that wrote it"});
      continue;
    }
    if (!fs::remove(path, error)) {
      removal.kept.push_back({path, "cannot be removed (" + error.message() + ")"});
      continue;
    }
    removal.removed.push_back(path);
  }
  return removal;
}

}  // namespace atlas
