add_library(projector
  scene/layout.cpp
  scene/viewing_region.cpp
  raytrace/latlong.cpp
  raytrace/cubemap.cpp
  raytrace/camera.cpp
  raytrace/ray_scene.cpp
  raytrace/cull.cpp
  image/image_io.cpp
  image/codec/codec_loader.cpp
  image/codec/write_file.cpp
  render/depth_map.cpp
  render/probe_image.cpp
  render/probe_score.cpp
  render/renderer.cpp
  render/materials.cpp
  render/reference.cpp
  evaluate/image_metrics.cpp
  evaluate/flip.cpp
  evaluate/silhouette.cpp
  evaluate/score.cpp
  pipeline/prepare.cpp
  pipeline/bake.cpp
  pipeline/fallback_authoring.cpp
  pipeline/check.cpp
  pipeline/scene_checks.cpp
  pipeline/sweep.cpp
  pipeline/evaluate.cpp
  report/html_report.cpp
  report/check_report.cpp
  report/evaluate_report.cpp
  report/mesh_report.cpp
)
target_include_directories(projector PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(projector PUBLIC meshprep embree ${IMATH_LIBRARY} TBB::tbb ${CMAKE_DL_LIBS})

# OpenImageIO lives in a module of its own, loaded on first use: its Debian
# build links ~260 libraries, 0.4 s at every start (projector/image/codec/codec.h).
add_library(panoprep_codec MODULE image/codec/codec_oiio.cpp)
target_include_directories(panoprep_codec PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(panoprep_codec PRIVATE panoprep_oiio)
set_target_properties(panoprep_codec PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_dependencies(projector panoprep_codec)
set_source_files_properties(image/codec/codec_loader.cpp PROPERTIES COMPILE_DEFINITIONS
  "PANOPREP_CODEC_DIR=\"${CMAKE_BINARY_DIR}/bin\"")
# The per-pixel work: no errno from sqrt, and no trapping compares, let GCC
# inline sqrt and if-convert the selects of the probe scoring loop, which then
# vectorises. (Neither file has a double -> float -> double round trip, which
# GCC 12's SLP folds.)
set_source_files_properties(render/renderer.cpp render/probe_score.cpp PROPERTIES COMPILE_OPTIONS
  "-O3;-ftree-vectorize;-fno-math-errno;-fno-trapping-math")
