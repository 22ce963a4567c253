add_library(meshprep
  mesh.cpp
  stats.cpp
  clean.cpp
  decimate/decimate.cpp
  decimate/error_model.cpp
  decimate/passes.cpp
  decimate/output.cpp
  decimate/manifold.cpp
  solids.cpp
  retopo/shells.cpp
  retopo/cgal_shells.cpp
  decimate/spatial_order.cpp
  decimate/viewing_region.cpp
  algo/radix_sort.cpp
  io/mesh_io.cpp
  io/gltf_read.cpp
  io/gltf_write.cpp
  io/gltf_schema.cpp
  io/obj.cpp
  io/ply.cpp
  io/off.cpp
  io/stl.cpp
  util/file.cpp
  util/progress.cpp
  util/log.cpp
  util/memory.cpp
)
target_include_directories(meshprep PUBLIC ${PROJECT_SOURCE_DIR} ${GLM_INCLUDE_DIR})
target_include_directories(meshprep PRIVATE ${TINYGLTF_INCLUDE_DIR} ${STB_INCLUDE_DIR})
target_compile_definitions(meshprep PUBLIC GLM_ENABLE_EXPERIMENTAL)
target_link_libraries(meshprep PUBLIC nlohmann_json::nlohmann_json TBB::tbb Threads::Threads)
target_link_libraries(meshprep PRIVATE CGAL::CGAL)
