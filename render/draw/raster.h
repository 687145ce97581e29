// The raster backend: a Drawing drawn by OpenGL (draw/canvas.h) at `dpi`
// pixels per inch, i.e. dpi/72 pixels per point. Geometry is anti-aliased by
// multisampling, text by FreeType's coverage at the scaled size, images are
// drawn with nearest-neighbour sampling so that cells stay sharp.
//
//   auto gl = atlas::CreateOffscreenContext();
//   atlas::Image png = atlas::RasterizeDrawing(*gl, drawing, 300);   // 7 in → 2100 px
#ifndef ATLAS_DRAW_RASTER_H_
#define ATLAS_DRAW_RASTER_H_

#include "draw/drawing.h"
#include "draw/image.h"
#include "draw/offscreen_context.h"

namespace atlas {

// The pixel size of a drawing at `dpi`: ⌈size · dpi / 72⌉ (to within 1e-6
// of a pixel, so 504 pt at 300 dpi is exactly 2100 px).
int RasterSize(double points, double dpi);

// Throws RenderError for a DPI outside 10…2400 or a raster the driver cannot
// hold.
Image RasterizeDrawing(OffscreenContext& context, const Drawing& drawing, double dpi,
                       int samples = 4);

}  // namespace atlas

#endif  // ATLAS_DRAW_RASTER_H_
