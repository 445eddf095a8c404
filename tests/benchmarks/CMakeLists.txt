# Every bench_*.cpp is one Google Benchmark program, registered in ctest with the label
# `benchmark`; it writes its results as JSON next to the binary.
find_package(benchmark REQUIRED)
function(geoflight_benchmark_test name)
  add_test(NAME ${name}
    COMMAND ${name} --benchmark_min_time=0.2 --benchmark_repetitions=3
            --benchmark_report_aggregates_only=true
            --benchmark_out=${CMAKE_CURRENT_BINARY_DIR}/${name}.json --benchmark_out_format=json)
  set_tests_properties(${name} PROPERTIES LABELS benchmark RUN_SERIAL TRUE)
endfunction()

file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE geoflight::world benchmark::benchmark geoflight_build_flags)
  target_compile_definitions(${name} PRIVATE GEOFLIGHT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  geoflight_benchmark_test(${name})
endforeach()

# The controller and plant steps once more for x86-64-v3 when the build is portable and this
# CPU runs such code: what the optional GEOFLIGHT_ARCH=x86-64-v3 build gives, in every run.
# bench_control_loop uses geoflight::core alone (header-only), so nothing it links was
# compiled for another instruction set.
if(NOT GEOFLIGHT_ARCH AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND NOT CMAKE_CROSSCOMPILING)
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS -march=x86-64-v3)
  check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"x86-64-v3\") ? 0 : 1; }"
                        GEOFLIGHT_CPU_RUNS_X86_64_V3)
  unset(CMAKE_REQUIRED_FLAGS)
  if(GEOFLIGHT_CPU_RUNS_X86_64_V3)
    add_executable(bench_control_loop_x86_64_v3 bench_control_loop.cpp)
    target_link_libraries(bench_control_loop_x86_64_v3 PRIVATE geoflight::core benchmark::benchmark geoflight_build_flags)
    target_compile_options(bench_control_loop_x86_64_v3 PRIVATE -march=x86-64-v3)
    geoflight_benchmark_test(bench_control_loop_x86_64_v3)
  endif()
endif()
