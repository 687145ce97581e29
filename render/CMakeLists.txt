# The figures, as two libraries: draw (a drawing layer that knows no physics)
# and figures (the atlas's figures, drawn with it from the typed results).
add_subdirectory(draw)
add_subdirectory(figures)
