add_library(panoprep_samples builder.cpp sample_scene.cpp sample_drop.cpp demo.cpp)
target_link_libraries(panoprep_samples PUBLIC meshprep projector)
