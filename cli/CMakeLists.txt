add_executable(panoprep
  main.cpp
  commands/info.cpp
  commands/check.cpp
  commands/sweep.cpp
  commands/convert.cpp
  commands/bake.cpp
  commands/render.cpp
  commands/evaluate.cpp
  commands/decimate.cpp
  commands/author_fallback.cpp
  parse.cpp
  commands/generate_sample.cpp
  commands/demo.cpp
  commands/preview.cpp
  commands/advise.cpp
)
target_link_libraries(panoprep PRIVATE meshprep projector panoprep_samples CLI11::CLI11)
