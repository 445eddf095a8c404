# The Python extension geoflight._geoflight: pybind11 bindings over geoflight::world and the
# core. Built by `pip install .` (scikit-build-core, pyproject.toml) or by the CMake build with
# -DGEOFLIGHT_BUILD_PYTHON=ON, which lays out an importable package in <build>/python.
set(PYBIND11_FINDPYTHON ON)  # pybind11 uses the Python found by the top-level CMakeLists.txt
find_package(pybind11 2.6 CONFIG REQUIRED)

file(GLOB GEOFLIGHT_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(geoflight_python MODULE NO_EXTRAS ${GEOFLIGHT_PYTHON_SOURCES})
set_target_properties(geoflight_python PROPERTIES
  OUTPUT_NAME _geoflight
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/geoflight)
target_link_libraries(geoflight_python PRIVATE geoflight::world geoflight_build_flags)

# The build tree's package: the Python sources beside the module, so that
# PYTHONPATH=<build>/python imports it without installing.
# Copied on every build (copy_if_different), not only when the module is relinked.
file(GLOB GEOFLIGHT_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/geoflight/*)
add_custom_target(geoflight_python_files ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/geoflight
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${GEOFLIGHT_PYTHON_FILES} ${CMAKE_CURRENT_BINARY_DIR}/geoflight
  VERBATIM)
add_dependencies(geoflight_python geoflight_python_files)

# The wheel (install component "python", relative to site-packages): the module, and the
# scenarios and meshes so that bare scenario names resolve in an installed package.
install(TARGETS geoflight_python LIBRARY DESTINATION geoflight COMPONENT python)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION geoflight/data COMPONENT python)
