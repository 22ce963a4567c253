include(GoogleTest)

add_executable(panoprep_tests
  test_util.cpp
  meshprep/io/io_roundtrip_test.cpp
  meshprep/io/io_formats_test.cpp
  meshprep/io/io_malformed_test.cpp
  meshprep/io/io_fuzz_test.cpp
  meshprep/io/gltf_validator_test.cpp
  meshprep/io/real_files_test.cpp
  meshprep/cgal_reference_test.cpp
  raytrace/latlong_test.cpp
  scene/layout_test.cpp
  raytrace/ray_scene_test.cpp
  raytrace/cull_test.cpp
  samples/sample_scene_test.cpp
  meshprep/toolchain_test.cpp
  render/depth_map_test.cpp
  render/scale_free_test.cpp
  render/blend_weights_test.cpp
  render/reproject_test.cpp
  render/renderer_test.cpp
  render/probe_image_test.cpp
  evaluate/metrics_test.cpp
  evaluate/contour_scores_test.cpp
  meshprep/decimate_test.cpp
  meshprep/radix_sort_test.cpp
  meshprep/spatial_order_test.cpp
  meshprep/manifold_test.cpp
  meshprep/solids_test.cpp
  meshprep/shells_test.cpp
  meshprep/viewing_region_test.cpp
  pipeline/check_test.cpp
  pipeline/sweep_test.cpp
  pipeline/prepare_test.cpp
  pipeline/shell_choice_test.cpp
  pipeline/check_run_test.cpp
  pipeline/scene_checks_test.cpp
  pipeline/advise_test.cpp
  preview/preview_site_test.cpp
  meshprep/progress_test.cpp
  meshprep/util_test.cpp
)
target_link_libraries(panoprep_tests PRIVATE meshprep projector panoprep_samples panoprep_oiio CGAL::CGAL GTest::gtest
                                             GTest::gtest_main)
target_compile_definitions(panoprep_tests PRIVATE PANOPREP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(panoprep_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

foreach(case info_json info_text info_missing_file info_malformed info_unknown_extension usage_errors help quiet convert
             bake_and_render clean_and_decimate
             sample_and_demo check_report_page preview_in_browser)
  add_test(NAME cli.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:panoprep>
                                    ${PROJECT_SOURCE_DIR} ${case})
endforeach()

# The extremes of docs/numerics.md through the commands.
foreach(case scales beyond_range degenerate probes_on_and_inside grazing_poles_seam)
  add_test(NAME extremes.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/extremes_test.sh $<TARGET_FILE:panoprep>
                                         ${PROJECT_SOURCE_DIR} ${case})
endforeach()

# The sample's drop on a one-node Slurm cluster started by the test (skips,
# saying why, only where the daemons cannot start).
add_test(NAME farm.slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/farm/slurm_test.sh $<TARGET_FILE:panoprep>
                                 ${PROJECT_SOURCE_DIR})
set_tests_properties(farm.slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)

if(PANOPREP_PYTHON)
  # The Python API under Debian's interpreter, against this build's module and program.
  add_test(NAME python.pytest
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PANOPREP_BIN=$<TARGET_FILE:panoprep>;PANOPREP_PLAIN_PAGES=1")
endif()
