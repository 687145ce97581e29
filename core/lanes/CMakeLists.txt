# The SIMD lanes and the batch: many orbits stepped at once, at the ISA level the CPU runs.
atlas_core_folder()
