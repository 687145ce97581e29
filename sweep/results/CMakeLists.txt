# atlas_sweep_results: what a sweep writes and how it is read back: the tile
# and cell codecs, atlas.csv, atlas.nc, the manifest and the result
# directory's contents and lock, LoadResult and VerifyResult.
add_library(atlas_sweep_results STATIC cell_codec.cc result.cc netcdf_result.cc netcdf_io.cc tiles.cc
  run_directory.cc shard_record.cc)
set_target_properties(atlas_sweep_results PROPERTIES POSITION_INDEPENDENT_CODE ON)
atlas_include_root(atlas_sweep_results sweep/results)
target_link_libraries(atlas_sweep_results
  PUBLIC atlas_sweep_config nlohmann_json::nlohmann_json
  PRIVATE atlas_files PkgConfig::NETCDF)
