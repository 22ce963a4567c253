add_library(projector
  latlong.cpp
  image_io.cpp
  ray_scene.cpp
  layout.cpp
  materials.cpp
  reference.cpp
  bake.cpp
  cubemap.cpp
  depth_map.cpp
  probe_image.cpp
  camera.cpp
  renderer.cpp
  probe_score.cpp
  image_metrics.cpp
  flip.cpp
  silhouette.cpp
  score.cpp
  fallback_authoring.cpp
  cull.cpp
)
target_include_directories(projector PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(projector PUBLIC meshprep embree panoprep_oiio TBB::tbb)
# The per-pixel work: no errno from sqrt, and no trapping compares, let GCC
# inline sqrt and if-convert the selects of the probe scoring loop, which then
# vectorises. (Neither file has a double -> float -> double round trip, which
# GCC 12's SLP folds.)
set_source_files_properties(renderer.cpp probe_score.cpp PROPERTIES COMPILE_OPTIONS
  "-O3;-ftree-vectorize;-fno-math-errno;-fno-trapping-math")
