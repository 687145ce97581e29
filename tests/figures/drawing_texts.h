// Test helper: the lines of text a Drawing holds, with their sizes.
#ifndef ATLAS_TESTS_FIGURES_DRAWING_TEXTS_H_
#define ATLAS_TESTS_FIGURES_DRAWING_TEXTS_H_

#include <string>
#include <vector>

#include "draw/drawing.h"

namespace atlas::testing {

struct DrawnText {
  std::string text;
  double size;
};

inline std::vector<DrawnText> TextsOf(const Drawing& drawing) {
  std::vector<DrawnText> texts;
  for (const DrawCommand& command : drawing.commands()) {
    if (const auto* t = std::get_if<TextCommand>(&command))
      texts.push_back({t->run.text, t->run.size});
  }
  return texts;
}

inline bool HasText(const Drawing& drawing, const std::string& text) {
  for (const DrawnText& t : TextsOf(drawing)) {
    if (t.text == text) return true;
  }
  return false;
}

}  // namespace atlas::testing

#endif  // ATLAS_TESTS_FIGURES_DRAWING_TEXTS_H_
