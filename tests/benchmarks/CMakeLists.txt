# Every bench_*.cpp is one Google Benchmark program, registered in ctest with the label
# `benchmark`; it writes its results as JSON next to the binary.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE geoflight::world benchmark::benchmark geoflight_build_flags)
  target_compile_definitions(${name} PRIVATE GEOFLIGHT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  add_test(NAME ${name}
    COMMAND ${name} --benchmark_min_time=0.2 --benchmark_repetitions=3
            --benchmark_report_aggregates_only=true
            --benchmark_out=${CMAKE_CURRENT_BINARY_DIR}/${name}.json --benchmark_out_format=json)
  set_tests_properties(${name} PROPERTIES LABELS benchmark RUN_SERIAL TRUE)
endforeach()
