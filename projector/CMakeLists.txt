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
)
target_include_directories(projector PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(projector PUBLIC meshprep embree panoprep_oiio TBB::tbb)
