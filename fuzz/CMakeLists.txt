# libFuzzer needs clang; scripts/fuzz configures a separate build for it.
add_executable(mesh_loader_fuzzer mesh_loader_fuzzer.cpp)
target_link_libraries(mesh_loader_fuzzer PRIVATE meshprep)
target_compile_options(mesh_loader_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(mesh_loader_fuzzer PRIVATE -fsanitize=fuzzer)
