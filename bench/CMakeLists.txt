add_executable(panoprep_bench_io io_bench.cpp)
target_include_directories(panoprep_bench_io PRIVATE ${OPENMESH_INCLUDE_DIR})
target_compile_definitions(panoprep_bench_io PRIVATE _USE_MATH_DEFINES)
target_link_libraries(panoprep_bench_io PRIVATE meshprep panoprep_samples benchmark::benchmark ${OPENMESH_CORE_LIBRARY})
# GCC 12 false positive inside OpenMesh headers.
target_compile_options(panoprep_bench_io PRIVATE -Wno-maybe-uninitialized)

# PANOPREP_BENCH_SCENE: a file scene in the sample's place.
add_library(panoprep_bench_file_scene STATIC file_scene.cpp)
target_link_libraries(panoprep_bench_file_scene PUBLIC projector panoprep_samples)
# A harness that prints one line a case (speed and quality in one run).
add_library(panoprep_bench_scene STATIC bench_scene.cpp)
target_link_libraries(panoprep_bench_scene PUBLIC projector panoprep_samples panoprep_bench_file_scene)
add_executable(panoprep_bench_render render_bench.cpp)
target_link_libraries(panoprep_bench_render PRIVATE panoprep_bench_scene)

# Between the probes: naive, panoprep and the oracles at the walk views, and popping along a path.
add_executable(panoprep_bench_between between_probes_bench.cpp)
target_link_libraries(panoprep_bench_between PRIVATE panoprep_bench_scene TBB::tbb)

# Decimation against meshoptimizer and CGAL's Lindstrom-Turk (in its own TU), scored by the silhouette metrics.
add_executable(panoprep_bench_decimate decimate_bench.cpp cgal_peer.cpp openmesh_peer.cpp)
target_include_directories(panoprep_bench_decimate PRIVATE ${OPENMESH_INCLUDE_DIR})
target_compile_definitions(panoprep_bench_decimate PRIVATE _USE_MATH_DEFINES)
target_link_libraries(panoprep_bench_decimate PRIVATE meshprep projector panoprep_samples panoprep_bench_file_scene
                                                      meshoptimizer::meshoptimizer
                                                      CGAL::CGAL ${OPENMESH_CORE_LIBRARY} ${OPENMESH_TOOLS_LIBRARY})

# Whole-process `panoprep decimate` against load + meshopt_simplify + write.
add_executable(panoprep_bench_pipeline pipeline_bench.cpp)
target_link_libraries(panoprep_bench_pipeline PRIVATE meshprep projector panoprep_samples meshoptimizer::meshoptimizer)

# Culling's reliability against its viewpoint count, from held-out viewpoints.
add_executable(panoprep_bench_cull cull_bench.cpp)
target_link_libraries(panoprep_bench_cull PRIVATE projector panoprep_samples TBB::tbb)

# Depth-map visibility against exact rays, by resolution, encoding and distance.
add_executable(panoprep_bench_visibility visibility_bench.cpp)
target_link_libraries(panoprep_bench_visibility PRIVATE projector panoprep_samples TBB::tbb)

# Each harness at a tiny size in the suite (bench/smoke.sh): it runs and prints its rows.
if(PANOPREP_TESTS)
  set(smoke bash ${CMAKE_CURRENT_SOURCE_DIR}/smoke.sh)
  add_test(NAME bench.decimate
           COMMAND ${smoke} "^culling: [0-9]+ of [0-9]+ faces hidden;^--- target 0\\.2 %;^panoprep decimate \\(layout\\) +faces +[0-9]+ .*chamfer [0-9.]+ deg;^panoprep decimate \\(layout, cull\\) +faces +[0-9]+ ;^meshopt_simplify +faces +[0-9]+;^CGAL Lindstrom-Turk +faces +[0-9]+;^OpenMesh quadric +faces +[0-9]+"
                   $<TARGET_FILE:panoprep_bench_decimate> 0.02 2)
  add_test(NAME bench.pipeline COMMAND ${smoke} "^  1\\.0 % = [0-9]+ faces: panoprep .*ratio [0-9.]+;^  0\\.2 % = "
                                       $<TARGET_FILE:panoprep_bench_pipeline> 0.02)
  add_test(NAME bench.render
           COMMAND ${smoke} "^speed dense bare embree rays, packets;^speed dense multiprobe depth.*of single rays, [0-9]+ % of packets;^quality low +scored best probe +mean WS-PSNR [0-9.]+ dB"
                   $<TARGET_FILE:panoprep_bench_render> 64)
  add_test(NAME bench.cull COMMAND ${smoke} "^sample at detail;^walk samples +32 +face-ray viewpoints 16 +ring 1 +near eyes on .*holes;groups off .*group rays"
                                   $<TARGET_FILE:panoprep_bench_cull> 0.02 2 64 64)
  set_tests_properties(bench.cull PROPERTIES ENVIRONMENT "PANOPREP_CULL_FAR=20")
  add_test(NAME bench.visibility
           COMMAND ${smoke} "^plaza: [0-9]+ points;^plaza +res +512 f32 .*0-5 m wrong [0-9.]+ %;^plaza\\+5km +res +1024 rgba8"
                   $<TARGET_FILE:panoprep_bench_visibility> 0.02 64 1024)
  add_test(NAME bench.between
           COMMAND ${smoke} "^between low +mean: naive [0-9.]+, scored best [0-9.]+.*oracle probe [0-9.]+;^popping low +naive +4 steps"
                   $<TARGET_FILE:panoprep_bench_between> 64 4 0.02)
  # The popping plot from the harness's CSVs (bench/popping_plot.py).
  add_test(NAME bench.popping_plot
           COMMAND bash -c "d=$(mktemp -d) && PANOPREP_POPPING_DIR=$d/p $0 64 4 0.02 >/dev/null && /usr/bin/python3 $1 $d/p $d/p.svg && [ $(grep -c '<polyline' $d/p.svg) = 24 ] && ls $d/p/low_best_step*.png >/dev/null && rm -rf $d"
                   $<TARGET_FILE:panoprep_bench_between> ${CMAKE_CURRENT_SOURCE_DIR}/popping_plot.py)
  add_test(NAME bench.io COMMAND ${smoke} "^BM_panoprep_read/obj;^BM_openmesh_read/ply;^BM_panoprep_write/glb"
                                 $<TARGET_FILE:panoprep_bench_io> --benchmark_min_time=0.001)
  # Its files in the build tree, not the machine's /tmp (570 MB at detail 1).
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/smoke-tmp)
  set_tests_properties(bench.io PROPERTIES ENVIRONMENT
                                           "PANOPREP_IO_DETAIL=0.05;TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/smoke-tmp")
  if(PANOPREP_PYTHON)
    add_test(NAME bench.python_threads
             COMMAND ${smoke} "^decimate [0-9]+ -> [0-9]+ faces: one .* two in two threads [0-9.]+ s = [0-9.]+x one"
                     /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_threads.py 0.02 0.05)
    set_tests_properties(bench.python_threads PROPERTIES ENVIRONMENT
                                                         "PYTHONPATH=${CMAKE_BINARY_DIR}/python;RUNS=1;PANOPREP_PLAIN_PAGES=1")
  endif()
endif()
