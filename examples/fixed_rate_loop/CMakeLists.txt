# A flight loop that uses geoflight::core only (header-only, Eigen only). Build it against an
# installed geoflight:
#   cmake -S examples/fixed_rate_loop -B build-example -DCMAKE_PREFIX_PATH=<install prefix>
#   cmake --build build-example && ./build-example/fixed_rate_loop
cmake_minimum_required(VERSION 3.22)
project(fixed_rate_loop LANGUAGES CXX)

# COMPONENTS core: only Eigen is looked for; FCL, OctoMap, yaml-cpp, Embree and tinyobjloader
# (what geoflight::world needs) may be absent.
find_package(geoflight 0.1 REQUIRED COMPONENTS core)

add_executable(fixed_rate_loop main.cpp)
target_link_libraries(fixed_rate_loop PRIVATE geoflight::core)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(fixed_rate_loop PRIVATE -Wall -Wextra -Wpedantic)
endif()
