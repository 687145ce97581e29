# atlas_figure_spec: what a figure may be asked for, by name — the colour
# maps (colormaps.h) and the file formats (figure_formats.h), each listed
# once. Names and no drawing, in headers: always there (also with
# -DATLAS_RENDER=OFF), below the sweep's config, which checks
# render.colormaps and render.formats against them, and below draw, which
# implements them.
add_library(atlas_figure_spec INTERFACE)
atlas_include_root(atlas_figure_spec figure_spec)
