// What a render wrote into a result directory DIR, and how the next render
// replaces it.
//
// Names. The renderer writes the atlas figure as DIR/atlas.<format> and each
// panel as DIR/panels/<layer>_<panel>.<format> (<layer> a drawable column of
// the result schema, <panel> the μ panel's index); AtlasFigureName (of the
// result directory, sweep/results/run_directory.h) and PanelFigureName make
// these names, relative to DIR, and IsRenderedFigureName is true for exactly
// the names they make.
//
// The record. DIR/figures.json lists every figure file the last render
// wrote — its name relative to DIR, its size and its FNV-1a 64 digest (as
// manifest.json lists the result's files) — and what drew them (layers,
// formats, width, dpi, columns). A render writes it atomically after its
// figures, under the directory lock its caller holds, and then removes each
// file the previous record listed and this render did not write, but only
// if its name is one the renderer makes (so it lies in DIR or DIR/panels)
// and it is still a regular file of the recorded size and digest. A file
// changed since (or replaced by a symbolic link) is kept and reported; a
// file the record does not list is never touched; a listed file that is
// gone is no matter.
//
//   const std::filesystem::path dir = "out/atlas";
//   const atlas::FigureList previous = atlas::ReadFigureList(dir);  // throws if malformed
//   atlas::FigureList list;
//   // write the figures, recording each:
//   const std::string name = atlas::AtlasFigureName(atlas::FigureFormat::kPng);  // atlas.png
//   list.files.push_back(atlas::RecordFigure(dir, name));
//   atlas::WriteFigureList(dir, list);
//   const atlas::FigureRemoval removal = atlas::RemoveReplacedFigures(dir, previous, list);
#ifndef ATLAS_FIGURES_FIGURE_LIST_H_
#define ATLAS_FIGURES_FIGURE_LIST_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "draw/figure_file.h"
#include "sweep/results/run_directory.h"

namespace atlas {

// "panels/mle_mean_0.png".
std::string PanelFigureName(std::string_view layer, int panel, FigureFormat format);
// True exactly for a name one of the two above makes, for any drawable layer
// (sweep/config/result_schema.h DrawableLayers), panel and format.
bool IsRenderedFigureName(std::string_view name);

// One file as the render wrote it.
struct RecordedFigure {
  std::string name;  // relative to DIR: "atlas.png", "panels/mle_mean_0.png"
  std::uint64_t bytes = 0;
  std::string fnv1a64;  // 16 hex digits (files/digest.h Hex64)
};

// The contents of DIR/figures.json.
struct FigureList {
  std::vector<std::string> layers;          // asked for, in order
  std::vector<std::string> skipped_layers;  // of those, not computed in this result
  std::vector<std::string> formats;         // "png", "pdf", "svg"
  double width_pt = 0;
  double dpi = 0;
  int columns = 0;
  std::vector<RecordedFigure> files;  // ReadFigureList: in the order of their names
};

// The record of the previous render into DIR; an empty list when DIR holds
// no figures.json. Throws RenderError, one line naming the file, when it
// cannot be read or is not such a record: nothing may be removed on the word
// of a file this program did not write.
FigureList ReadFigureList(const std::filesystem::path& dir);

// DIR/`name` as it is on disk now. Throws RenderError when it cannot be read.
RecordedFigure RecordFigure(const std::filesystem::path& dir, const std::string& name);

// Writes DIR/figures.json atomically (files/atomic_file.h). Throws RenderError.
void WriteFigureList(const std::filesystem::path& dir, const FigureList& list);

// A file of the previous record that was left in place, and why.
struct KeptFigure {
  std::filesystem::path path;
  std::string why;  // "changed since the render that wrote it", …
};

struct FigureRemoval {
  std::vector<std::filesystem::path> removed;
  std::vector<KeptFigure> kept;
};

// Removes the files of `previous` that `current` does not list, by the rule
// above; what it kept, it says why.
FigureRemoval RemoveReplacedFigures(const std::filesystem::path& dir, const FigureList& previous,
                                    const FigureList& current);

}  // namespace atlas

#endif  // ATLAS_FIGURES_FIGURE_LIST_H_
