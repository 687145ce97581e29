# atlas_core: the model, its invariants and curvature, the integrators, the
# indicators and the balanced families. Depends on no other folder. Exported
# as CurvatureAtlas::core (cmake/package.cmake); position-independent so that
# shared objects (the Python module, a consumer's plugin) can link it.
#
# Its folders group its files by concept, each folder's CMakeLists.txt says
# what it holds; a header's include name stays "core/<name>.h" whatever its
# folder (cmake/include_roots.cmake). isa/ is the batch's kernel, below.
add_library(atlas_core STATIC)
add_library(CurvatureAtlas::core ALIAS atlas_core)
# A folder's sources (every *.cc in it) join atlas_core.
function(atlas_core_folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  target_sources(atlas_core PRIVATE ${sources})
endfunction()
foreach(folder model random integrators lanes indicators balance control)
  add_subdirectory(${folder})
endforeach()
# The batch's internals and the RQA kernels' bodies (*.inc) only for core's
# own sources (and the white-box test of the lanes, tests/CMakeLists.txt).
atlas_include_root(atlas_core core PRIVATE batch_internal.h)
get_target_property(core_public_root atlas_core ATLAS_PUBLIC_ROOT)
get_target_property(core_private_root atlas_core ATLAS_PRIVATE_ROOT)
set_target_properties(atlas_core PROPERTIES EXPORT_NAME core
  OUTPUT_NAME curvature_atlas_core POSITION_INDEPENDENT_CODE ON)
target_link_libraries(atlas_core
  PUBLIC Eigen3::Eigen
  PRIVATE Boost::headers Ceres::ceres nlohmann_json::nlohmann_json)

# The batched kernel, one copy per instruction-set level (core/batch.h picks
# the best the CPU runs). Each copy keeps the project's -ffp-contract=off, so
# every level computes the same bits. Off x86-64 only the portable copy is built.
set(atlas_batch_levels baseline)
set(atlas_batch_flags_baseline "")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  list(APPEND atlas_batch_levels avx2 avx512)
  set(atlas_batch_flags_avx2 -mavx2)
  set(atlas_batch_flags_avx512 -mavx512f -mavx512dq -mavx512vl)
endif()
foreach(level IN LISTS atlas_batch_levels)
  add_library(atlas_batch_${level} OBJECT isa/batch_kernels.cc)
  target_include_directories(atlas_batch_${level} PRIVATE ${core_public_root} ${core_private_root})
  target_compile_definitions(atlas_batch_${level} PRIVATE ATLAS_BATCH_LEVEL=batch_${level})
  target_compile_options(atlas_batch_${level} PRIVATE ${atlas_batch_flags_${level}})
  target_sources(atlas_core PRIVATE $<TARGET_OBJECTS:atlas_batch_${level}>)
  string(TOUPPER ${level} level_upper)
  target_compile_definitions(atlas_core PRIVATE ATLAS_BATCH_HAS_${level_upper}=1)
endforeach()
