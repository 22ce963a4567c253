# The panoprep Python module against Debian's /usr/bin/python3 (other
# Pythons on a machine, such as a pyenv shim first in PATH, are not used):
# build/python/panoprep/ holds the package, importable with
# PYTHONPATH=build/python.
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python panoprep's module is built for")
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)

set(package_dir ${CMAKE_BINARY_DIR}/python/panoprep)
pybind11_add_module(panoprep_python NO_EXTRAS module.cpp)
set_target_properties(panoprep_python PROPERTIES OUTPUT_NAME _panoprep LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_compile_definitions(panoprep_python PRIVATE PANOPREP_VERSION="${PROJECT_VERSION}")
target_link_libraries(panoprep_python PRIVATE meshprep projector panoprep_samples)
foreach(f __init__.py __init__.pyi py.typed)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/panoprep/${f} ${package_dir}/${f} COPYONLY)
endforeach()
