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

// Whether consecutive lines of the drawing, joined by single spaces, read
// `text` (a title or label wrapped into lines; one line is a run of one);
// with `prefix`, whether they begin with it.
inline bool HasLines(const Drawing& drawing, const std::string& text, bool prefix = false) {
  const std::vector<DrawnText> texts = TextsOf(drawing);
  for (std::size_t k = 0; k < texts.size(); ++k) {
    std::string joined = texts[k].text;
    for (std::size_t next = k + 1;; ++next) {
      if (joined.size() >= text.size()) {
        if (prefix ? joined.rfind(text, 0) == 0 : joined == text) return true;
        break;
      }
      if (next == texts.size() || text.rfind(joined + " ", 0) != 0) break;
      joined += " " + texts[next].text;
    }
  }
  return false;
}

}  // namespace atlas::testing

#endif  // ATLAS_TESTS_FIGURES_DRAWING_TEXTS_H_
