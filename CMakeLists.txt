cmake_minimum_required(VERSION 3.22)
project(geoflight VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GEOFLIGHT_BUILD_TESTS "Build the unit tests" ON)
option(GEOFLIGHT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(GEOFLIGHT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GEOFLIGHT_FUZZ "Build the libFuzzer targets under tests/fuzz (clang only)" OFF)
option(GEOFLIGHT_BUILD_PYTHON "Build the Python extension (pip install . turns it on)" OFF)

include(GNUInstallDirs)

# Warnings and sanitizers are properties of this build, not of the exported targets.
add_library(geoflight_build_flags INTERFACE)
target_compile_options(geoflight_build_flags INTERFACE -Wall -Wextra -Wpedantic)
if(GEOFLIGHT_SANITIZE)
  # -O1 -g1 after the build type's flags (the last -O and -g win): line tables are all a
  # sanitizer's stack trace needs, and against RelWithDebInfo's -O2 -g this halves the
  # sanitizer tree's compile time (test_controller.cpp 76 s -> 32 s, obstacle_world.cpp
  # 32 s -> 16 s, measured 2026-12-17 on the 2-vCPU EPYC VM); -O1 is what ASan recommends.
  target_compile_options(geoflight_build_flags INTERFACE
    -O1 -g1 -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(geoflight_build_flags INTERFACE -fsanitize=address,undefined)
endif()

# ---- geoflight::core: header-only, Eigen only -------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(geoflight_core INTERFACE)
add_library(geoflight::core ALIAS geoflight_core)
set_target_properties(geoflight_core PROPERTIES EXPORT_NAME core)
target_include_directories(geoflight_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(geoflight_core INTERFACE Eigen3::Eigen)
target_compile_features(geoflight_core INTERFACE cxx_std_17)
# An optional build for newer CPUs, for example GEOFLIGHT_ARCH=x86-64-v3 (AVX2, FMA, BMI2):
# -march=<it> on geoflight::core's interface, so that it is exported with the package and
# every consumer compiles the headers for the same instruction set. It must be: Eigen aligns
# fixed-size members to 32 bytes with AVX and to 16 without (EIGEN_MAX_STATIC_ALIGN_BYTES), so
# a world library and a consumer compiled apart would disagree on the layout of every struct
# that holds one. Empty (the default): portable x86-64. FMA contraction changes results in
# the last bits, not the behaviour.
set(GEOFLIGHT_ARCH "" CACHE STRING "-march for geoflight and its consumers (empty: the compiler's default)")
if(GEOFLIGHT_ARCH)
  target_compile_options(geoflight_core INTERFACE -march=${GEOFLIGHT_ARCH})
endif()

# ---- geoflight::world: geometry, sensors, map, scenarios, runner -------------------------
find_package(fcl 0.7 REQUIRED)
find_package(ccd REQUIRED)
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(embree 3 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

file(GLOB_RECURSE GEOFLIGHT_WORLD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(geoflight_world ${GEOFLIGHT_WORLD_SOURCES})
add_library(geoflight::world ALIAS geoflight_world)
set_target_properties(geoflight_world PROPERTIES EXPORT_NAME world POSITION_INDEPENDENT_CODE ON)
target_link_libraries(geoflight_world
  PUBLIC geoflight_core
  PRIVATE fcl octomap octomath yaml-cpp embree tinyobjloader::tinyobjloader
          $<BUILD_INTERFACE:geoflight_build_flags>
          # Header-only, used by src/runner/summary_json.cpp alone: nothing to link, so the
          # installed package neither exports nor looks for it.
          $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_include_directories(geoflight_world PRIVATE ${OCTOMAP_INCLUDE_DIRS})
# The installed tree knows where its data files are; the build tree uses the source's data/.
# On the files that read them, so that the other objects do not depend on the prefix.
set_source_files_properties(src/scenario/data_paths.cpp src/world/mesh_io.cpp PROPERTIES COMPILE_DEFINITIONS
  "GEOFLIGHT_SOURCE_DATA_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/data\";GEOFLIGHT_INSTALL_DATA_DIR=\"${CMAKE_INSTALL_FULL_DATADIR}/geoflight\"")
# The library is compiled twice by ./scripts/test.sh: by pip install . (the Python package)
# and by the CMake build. Through ccache the second compile is a cache hit.
option(GEOFLIGHT_CCACHE "Compile the world library through ccache" OFF)
if(GEOFLIGHT_CCACHE)
  find_program(GEOFLIGHT_CCACHE_PROGRAM ccache REQUIRED)
  set_target_properties(geoflight_world PROPERTIES CXX_COMPILER_LAUNCHER ${GEOFLIGHT_CCACHE_PROGRAM})
endif()

# ---- apps ---------------------------------------------------------------------------------
find_package(CLI11 REQUIRED)
add_executable(uav_sim apps/uav_sim/main.cpp)
target_link_libraries(uav_sim PRIVATE geoflight::world CLI11::CLI11 geoflight_build_flags)
target_compile_definitions(uav_sim PRIVATE
  GEOFLIGHT_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  GEOFLIGHT_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/geoflight")

# ---- Python package ------------------------------------------------------------------------
if(GEOFLIGHT_BUILD_PYTHON)
  # Here rather than in python/: tests/ runs the build's module with this interpreter.
  find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
  add_subdirectory(python)
endif()

# ---- tests and benchmarks -----------------------------------------------------------------
if(GEOFLIGHT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---- install and export -------------------------------------------------------------------
include(CMakePackageConfigHelpers)
install(DIRECTORY include/geoflight DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS geoflight_core geoflight_world EXPORT geoflightTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS uav_sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/geoflight)
install(PROGRAMS scripts/plot_flight.py scripts/flight_viewer.py scripts/flight_animation.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/geoflight)
install(FILES scripts/flight_viewer.html DESTINATION ${CMAKE_INSTALL_DATADIR}/geoflight)
install(EXPORT geoflightTargets NAMESPACE geoflight:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/geoflight)
configure_package_config_file(cmake/geoflightConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/geoflightConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/geoflight)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/geoflightConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/geoflightConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/geoflightConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/geoflight)
