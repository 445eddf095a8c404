# One GoogleTest executable per folder under tests/ (core, world, ...): every test_*.cpp in
# the folder is part of it, so adding a test never means editing this file.
find_package(GTest REQUIRED)
option(GEOFLIGHT_PCH_TESTS "Precompile the headers every test file includes" ON)
include(GoogleTest)

function(geoflight_test_suite name link)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/test_*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${name} ${sources})
  # GoogleTest and Eigen parsed once per executable rather than once per test file (about 2 s
  # of each file's compile, measured 2026-12-17 on the 2-vCPU EPYC VM).
  if(GEOFLIGHT_PCH_TESTS)
    target_precompile_headers(test_${name} PRIVATE <gtest/gtest.h> <Eigen/Dense> <vector> <string>)
  endif()
  target_link_libraries(test_${name} PRIVATE ${link} GTest::gtest GTest::gtest_main geoflight_build_flags)
  target_compile_definitions(test_${name} PRIVATE
    GEOFLIGHT_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    GEOFLIGHT_UAV_SIM="$<TARGET_FILE:uav_sim>")
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ${name})
endfunction()

geoflight_test_suite(core geoflight::core)

# ---- every core header on its own, as flight firmware builds it (label core) -------------
# One translation unit per header (each must be self-contained), generated at configure time
# for every header the glob finds, compiled in the normal build: a throw, an RTTI use or a
# warning in a core header breaks the build. -O0: only the front end's checks are wanted.
# Compile-only checks without sanitizer flags: the sanitizer tree would repeat the release
# tree's compile of the same code with the same flags, so it leaves them out.
if(NOT GEOFLIGHT_SANITIZE)
  set(core_header_flags -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic -Werror -Wdouble-promotion)
  file(GLOB_RECURSE core_headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
    ${PROJECT_SOURCE_DIR}/include/geoflight/core/*.hpp ${PROJECT_SOURCE_DIR}/include/geoflight/math/*.hpp
    ${PROJECT_SOURCE_DIR}/include/geoflight/state/*.hpp ${PROJECT_SOURCE_DIR}/include/geoflight/model/*.hpp
    ${PROJECT_SOURCE_DIR}/include/geoflight/control/*.hpp ${PROJECT_SOURCE_DIR}/include/geoflight/estimation/*.hpp
    ${PROJECT_SOURCE_DIR}/include/geoflight/planning/*.hpp ${PROJECT_SOURCE_DIR}/include/geoflight/trajectory/*.hpp
    ${PROJECT_SOURCE_DIR}/include/geoflight/sim/*.hpp)
  set(core_header_sources "")
  foreach(h IN LISTS core_headers)
    string(MAKE_C_IDENTIFIER "${h}" name)
    set(tu ${CMAKE_CURRENT_BINARY_DIR}/core_headers/${name}.cpp)
    file(CONFIGURE OUTPUT ${tu} CONTENT "#include \"${h}\"\n")
    list(APPEND core_header_sources ${tu})
  endforeach()
  # The single-precision instantiations of the core (tests/core/float_instantiation_*.cpp) are
  # held to the same flags: a double constant in a float cycle is a -Wdouble-promotion error.
  # The double ones (double_instantiation_*.cpp) check the no-throw build of the default scalar.
  file(GLOB float_instantiations CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/float_instantiation_*.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/core/double_instantiation_*.cpp)
  add_library(core_headers_no_exceptions OBJECT ${core_header_sources} ${float_instantiations})
  target_link_libraries(core_headers_no_exceptions PRIVATE geoflight::core)
  target_compile_options(core_headers_no_exceptions PRIVATE ${core_header_flags} -O0)
  list(LENGTH core_headers n_core_headers)
  # The test rebuilds the target (a no-op when the build is current), so that ctest -L core
  # reports a header that stopped compiling.
  add_test(NAME core_headers_no_exceptions
    COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target core_headers_no_exceptions)
  set_tests_properties(core_headers_no_exceptions PROPERTIES LABELS core)
  string(JOIN " " core_header_flags_text ${core_header_flags})
  message(STATUS "${n_core_headers} core headers, each compiled alone with ${core_header_flags_text}")
endif()
geoflight_test_suite(world geoflight::world)
# test_map.cpp compares the map's octree with octomap's own updates of the same scans.
target_link_libraries(test_world PRIVATE octomap octomath)
target_include_directories(test_world PRIVATE ${OCTOMAP_INCLUDE_DIRS})
geoflight_test_suite(app geoflight::world)
if(TARGET test_app)
  add_dependencies(test_app uav_sim)
endif()

if(GEOFLIGHT_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(GEOFLIGHT_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- install (tests/install/install_consumer.cmake, label `install`) ----------------------
# cmake --install into a scratch prefix, then configure, build and run examples/fixed_rate_loop
# and two small consumers against that prefix alone; geoflight::core must need no FCL,
# OctoMap or yaml-cpp header or include path.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
          -DBUILD_TYPE=$<CONFIG> -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_consumer.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 900 RUN_SERIAL TRUE)

# ---- firmware (tests/firmware/run_m7.cmake, label `firmware`) ------------------------------
# examples/firmware_m7 cross-built for a Cortex-M7 and flown under QEMU; skipped when the cross
# toolchain or QEMU is missing (./scripts/test.sh installs them).
add_test(NAME firmware_m7
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/firmware_m7
          -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/run_m7.cmake)
set_tests_properties(firmware_m7 PROPERTIES LABELS firmware TIMEOUT 900 SKIP_REGULAR_EXPRESSION "geoflight-firmware-skip")

# ---- Python package (tests/python, label `python`; its benchmark, label `benchmark`) -------
# Against the package pip installed into a virtual environment (scripts/test.sh passes that
# environment's interpreter as GEOFLIGHT_PYTHON_TEST_INTERPRETER), or else against the module
# this build made (GEOFLIGHT_BUILD_PYTHON=ON), through PYTHONPATH. pytest must be importable.
set(GEOFLIGHT_PYTHON_TEST_INTERPRETER "" CACHE FILEPATH
    "Python with geoflight installed, for the tests under tests/python (empty: the build's module)")
set(python_env "GEOFLIGHT_UAV_SIM=$<TARGET_FILE:uav_sim>")
if(GEOFLIGHT_PYTHON_TEST_INTERPRETER)
  set(python_exe ${GEOFLIGHT_PYTHON_TEST_INTERPRETER})
elseif(GEOFLIGHT_BUILD_PYTHON)
  set(python_exe ${Python_EXECUTABLE})
  list(APPEND python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
endif()
if(python_exe)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(t IN LISTS python_tests)
    get_filename_component(n ${t} NAME_WE)
    add_test(NAME python_${n} COMMAND ${python_exe} -m pytest -q -p no:cacheprovider ${t}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python_${n} PROPERTIES LABELS python ENVIRONMENT "${python_env}" TIMEOUT 900)
  endforeach()
  if(GEOFLIGHT_BUILD_BENCHMARKS)
    foreach(b bench_core_step bench_flights)
      add_test(NAME python_${b} COMMAND ${python_exe} ${CMAKE_CURRENT_SOURCE_DIR}/python/${b}.py
               WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
      set_tests_properties(python_${b} PROPERTIES LABELS benchmark ENVIRONMENT "${python_env}" TIMEOUT 900)
    endforeach()
  endif()
endif()

# ---- The flight viewer in headless Chromium (tests/viewer, label viewer) -------------------
# Debian's python3 (numpy, PIL from python3-matplotlib's dependencies), as uav_sim --plot runs
# the scripts; skipped when no chromium is installed.
find_program(GEOFLIGHT_VIEWER_PYTHON NAMES python3 HINTS /usr/bin)
if(GEOFLIGHT_VIEWER_PYTHON)
  add_test(NAME viewer_browser
           COMMAND ${GEOFLIGHT_VIEWER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/test_viewer_browser.py
                   $<TARGET_FILE:uav_sim> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/viewer_browser)
  set_tests_properties(viewer_browser PROPERTIES LABELS viewer TIMEOUT 900
                       SKIP_REGULAR_EXPRESSION "geoflight-viewer-skip")
endif()
