# The counter-based random stream, and the initial conditions drawn from it on an energy surface.
atlas_core_folder()
