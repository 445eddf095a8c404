# The fixed-rate loop example as bare-metal Cortex-M7 firmware (QEMU mps2-an500), built with
# the flight-firmware flags: no exceptions, no RTTI, no heap, warnings as errors.
#   cmake -S examples/firmware_m7 -B build-m7 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/cortex-m7.cmake
#   cmake --build build-m7
#   qemu-system-arm -machine mps2-an500 -nographic -monitor none -serial none \
#     -semihosting-config enable=on,target=native -icount shift=0 -kernel build-m7/firmware_m7.elf
# ctest runs this as the test `firmware_m7` (tests/firmware/run_m7.cmake).
cmake_minimum_required(VERSION 3.22)
project(geoflight_firmware_m7 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(GEOFLIGHT_INCLUDE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../include" CACHE PATH "geoflight's include/ (the core headers)")
set(EIGEN3_INCLUDE_DIR "/usr/include/eigen3" CACHE PATH "Eigen's headers (header-only, any host copy)")

add_library(firmware_flags INTERFACE)
target_include_directories(firmware_flags INTERFACE
  ${GEOFLIGHT_INCLUDE_DIR} ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/../fixed_rate_loop)
target_include_directories(firmware_flags SYSTEM INTERFACE ${EIGEN3_INCLUDE_DIR})
# NDEBUG: the asserts of Eigen and the core are for the host's tests.
target_compile_definitions(firmware_flags INTERFACE NDEBUG)
target_compile_options(firmware_flags INTERFACE -O2 -Wall -Wextra -Wpedantic -Werror
  $<$<COMPILE_LANGUAGE:CXX>:-Wdouble-promotion>)

add_executable(firmware_m7 main.cpp firmware_io.cpp startup.c)
set_source_files_properties(startup.c PROPERTIES COMPILE_OPTIONS "-std=c11")
set_target_properties(firmware_m7 PROPERTIES SUFFIX ".elf")
target_link_libraries(firmware_m7 PRIVATE firmware_flags)
target_link_options(firmware_m7 PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500.ld -Wl,-Map=firmware_m7.map)
set_target_properties(firmware_m7 PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an500.ld)

# One translation unit per part, for its code size (arm-none-eabi-size on each object): the
# controller, the allocator and the estimators in float (the firmware's) and in double.
add_library(size_probes_float OBJECT size_controller.cpp size_allocator.cpp size_estimator.cpp)
target_compile_definitions(size_probes_float PRIVATE GEOFLIGHT_PROBE_SCALAR=float)
add_library(size_probes_double OBJECT size_controller.cpp size_allocator.cpp size_estimator.cpp)
target_compile_definitions(size_probes_double PRIVATE GEOFLIGHT_PROBE_SCALAR=double)
foreach(probes size_probes_float size_probes_double)
  target_link_libraries(${probes} PRIVATE firmware_flags)
endforeach()
