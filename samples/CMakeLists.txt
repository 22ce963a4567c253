add_library(panoprep_samples builder.cpp sample_scene.cpp demo.cpp html_report.cpp)
target_link_libraries(panoprep_samples PUBLIC meshprep projector)
