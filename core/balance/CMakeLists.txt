# The balanced states of the heavy top: the stationary states, the Staude rotations, their analysis.
atlas_core_folder()
