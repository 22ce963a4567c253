add_executable(panoprep_bench_io io_bench.cpp)
target_include_directories(panoprep_bench_io PRIVATE ${OPENMESH_INCLUDE_DIR})
target_compile_definitions(panoprep_bench_io PRIVATE _USE_MATH_DEFINES)
target_link_libraries(panoprep_bench_io PRIVATE meshprep panoprep_samples benchmark::benchmark ${OPENMESH_CORE_LIBRARY})
# GCC 12 false positive inside OpenMesh headers.
target_compile_options(panoprep_bench_io PRIVATE -Wno-maybe-uninitialized)

# A harness that prints one line a case (speed and quality in one run).
add_executable(panoprep_bench_render render_bench.cpp)
target_link_libraries(panoprep_bench_render PRIVATE projector panoprep_samples)

# Decimation against meshoptimizer and CGAL's Lindstrom-Turk (in its own TU), scored by the silhouette metrics.
add_executable(panoprep_bench_decimate decimate_bench.cpp cgal_peer.cpp)
target_link_libraries(panoprep_bench_decimate PRIVATE meshprep projector panoprep_samples meshoptimizer::meshoptimizer
                                                      CGAL::CGAL)

# Whole-process `panoprep decimate` against load + meshopt_simplify + write.
add_executable(panoprep_bench_pipeline pipeline_bench.cpp)
target_link_libraries(panoprep_bench_pipeline PRIVATE meshprep projector panoprep_samples meshoptimizer::meshoptimizer)
