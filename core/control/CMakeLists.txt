# Curvature-driven control, the minimum-effort optimal control, and the GCCT benchmark of the two.
atlas_core_folder()
