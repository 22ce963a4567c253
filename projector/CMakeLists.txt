add_library(projector
  latlong.cpp
  image_io.cpp
  ray_scene.cpp
  layout.cpp
  preview.cpp
)
target_include_directories(projector PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(projector PUBLIC meshprep embree panoprep_oiio TBB::tbb)
