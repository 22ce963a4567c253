# Every dependency is a Debian 12 package (scripts/setup installs them all).
# A missing one stops the configure step with the package to install.

function(panoprep_require found what package)
  if(NOT ${found})
    message(FATAL_ERROR "panoprep: ${what} not found. Install it with: "
                        "sudo apt-get install ${package}   (or run scripts/setup)")
  endif()
endfunction()

find_package(Threads REQUIRED)

find_package(glm CONFIG QUIET)
find_path(GLM_INCLUDE_DIR glm/glm.hpp)
panoprep_require(GLM_INCLUDE_DIR "GLM" libglm-dev)

find_package(nlohmann_json CONFIG QUIET)
panoprep_require(nlohmann_json_FOUND "nlohmann-json" nlohmann-json3-dev)

find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h)
panoprep_require(TINYGLTF_INCLUDE_DIR "tinygltf" libtinygltf-dev)
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb)
panoprep_require(STB_INCLUDE_DIR "stb" libstb-dev)

find_package(CLI11 CONFIG QUIET)
if(NOT CLI11_FOUND)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp)
  panoprep_require(CLI11_INCLUDE_DIR "CLI11" libcli11-dev)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE ${CLI11_INCLUDE_DIR})
endif()

find_package(embree 3 CONFIG QUIET)
panoprep_require(embree_FOUND "Embree 3" libembree-dev)

find_package(TBB CONFIG QUIET)
panoprep_require(TBB_FOUND "TBB" libtbb-dev)

# Debian's OpenImageIOConfig names /usr/include/opencv4 in its interface
# (only there with libopencv-dev): find the library directly instead.
find_path(OIIO_INCLUDE_DIR OpenImageIO/imageio.h)
find_library(OIIO_LIBRARY OpenImageIO)
find_library(OIIO_UTIL_LIBRARY OpenImageIO_Util)
panoprep_require(OIIO_LIBRARY "OpenImageIO" libopenimageio-dev)
panoprep_require(OIIO_INCLUDE_DIR "OpenImageIO headers" libopenimageio-dev)
add_library(panoprep_oiio INTERFACE)
target_include_directories(panoprep_oiio INTERFACE ${OIIO_INCLUDE_DIR})
find_library(IMATH_LIBRARY NAMES Imath Imath-3_1)
panoprep_require(IMATH_LIBRARY "Imath" libimath-dev)
target_link_libraries(panoprep_oiio INTERFACE ${OIIO_LIBRARY} ${OIIO_UTIL_LIBRARY} ${IMATH_LIBRARY})

find_package(CGAL CONFIG QUIET)
panoprep_require(CGAL_FOUND "CGAL" libcgal-dev)

find_path(OPENMESH_INCLUDE_DIR OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh)
find_library(OPENMESH_CORE_LIBRARY OpenMeshCore)
find_library(OPENMESH_TOOLS_LIBRARY OpenMeshTools)
panoprep_require(OPENMESH_CORE_LIBRARY "OpenMesh" libopenmesh-dev)

find_package(meshoptimizer CONFIG QUIET)
panoprep_require(meshoptimizer_FOUND "meshoptimizer" libmeshoptimizer-dev)

if(PANOPREP_TESTS)
  find_package(GTest CONFIG QUIET)
  panoprep_require(GTest_FOUND "GoogleTest" "libgtest-dev libgmock-dev")
endif()
if(PANOPREP_BENCH)
  find_package(benchmark CONFIG QUIET)
  panoprep_require(benchmark_FOUND "Google Benchmark" libbenchmark-dev)
endif()
