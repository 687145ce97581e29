# atlas_files: the rules for every file the program touches (files/owned_files.h):
# how its temporaries are named and recognised, how a file is opened to be
# read, which directories it writes into; and the atomic writer and the
# checksum built on them (atomic_file.h, digest.h). Below the sweep and draw libraries.
add_library(atlas_files STATIC owned_files.cc atomic_file.cc digest.cc)
atlas_include_root(atlas_files files)
set_target_properties(atlas_files PROPERTIES POSITION_INDEPENDENT_CODE ON)
