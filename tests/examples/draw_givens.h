// The names the usage examples of draw/'s headers use without declaring
// them (tools/header-examples): a drawing, an image, an off-screen context.
#ifndef ATLAS_TESTS_EXAMPLES_DRAW_GIVENS_H_
#define ATLAS_TESTS_EXAMPLES_DRAW_GIVENS_H_

#include <memory>

#include "draw/drawing.h"
#include "draw/image.h"
#include "draw/offscreen_context.h"

namespace atlas_examples {

inline const atlas::Drawing drawing(504, 360);  // 7 in × 5 in
inline const atlas::Image image(640, 480);
inline const std::unique_ptr<atlas::OffscreenContext> context_owner =
    atlas::CreateOffscreenContext();
inline const atlas::OffscreenContext& context = *context_owner;

}  // namespace atlas_examples

#endif  // ATLAS_TESTS_EXAMPLES_DRAW_GIVENS_H_
