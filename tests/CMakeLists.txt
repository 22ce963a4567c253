include(GoogleTest)

add_executable(panoprep_tests
  test_util.cpp
  io_roundtrip_test.cpp
  io_formats_test.cpp
  io_malformed_test.cpp
  io_fuzz_test.cpp
  gltf_validator_test.cpp
  real_files_test.cpp
  cgal_reference_test.cpp
  latlong_test.cpp
  layout_test.cpp
  ray_scene_test.cpp
  sample_scene_test.cpp
  toolchain_test.cpp
  depth_map_test.cpp
  renderer_test.cpp
  probe_image_test.cpp
  metrics_test.cpp
  decimate_test.cpp
  radix_sort_test.cpp
  spatial_order_test.cpp
  manifold_test.cpp
  solids_test.cpp
  viewing_region_test.cpp
  art_drop_test.cpp
  sweep_test.cpp
  progress_test.cpp
)
target_link_libraries(panoprep_tests PRIVATE meshprep projector panoprep_samples panoprep_oiio CGAL::CGAL GTest::gtest
                                             GTest::gtest_main)
target_compile_definitions(panoprep_tests PRIVATE PANOPREP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(panoprep_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

foreach(case info_json info_text info_missing_file info_malformed info_unknown_extension usage_errors help quiet convert
             bake_and_render clean_and_decimate
             sample_and_demo)
  add_test(NAME cli.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:panoprep>
                                    ${PROJECT_SOURCE_DIR} ${case})
endforeach()
