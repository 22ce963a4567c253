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
  art_drop.cpp
  sweep.cpp
  score.cpp
  fallback_authoring.cpp
  cull.cpp
  codec/codec_loader.cpp
  codec/write_file.cpp
)
target_include_directories(projector PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(projector PUBLIC meshprep embree ${IMATH_LIBRARY} TBB::tbb ${CMAKE_DL_LIBS})

# OpenImageIO lives in a module of its own, loaded on first use: its Debian
# build links ~260 libraries, 0.4 s at every start (projector/codec/codec.h).
add_library(panoprep_codec MODULE codec/codec_oiio.cpp)
target_include_directories(panoprep_codec PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(panoprep_codec PRIVATE panoprep_oiio)
set_target_properties(panoprep_codec PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_dependencies(projector panoprep_codec)
set_source_files_properties(codec/codec_loader.cpp PROPERTIES COMPILE_DEFINITIONS
  "PANOPREP_CODEC_DIR=\"${CMAKE_BINARY_DIR}/bin\"")
# The per-pixel work: no errno from sqrt, and no trapping compares, let GCC
# inline sqrt and if-convert the selects of the probe scoring loop, which then
# vectorises. (Neither file has a double -> float -> double round trip, which
# GCC 12's SLP folds.)
set_source_files_properties(renderer.cpp probe_score.cpp PROPERTIES COMPILE_OPTIONS
  "-O3;-ftree-vectorize;-fno-math-errno;-fno-trapping-math")
