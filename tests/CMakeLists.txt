# One GoogleTest executable per folder under tests/ (core, world, ...): every test_*.cpp in
# the folder is part of it, so adding a test never means editing this file.
find_package(GTest REQUIRED)
include(GoogleTest)

function(geoflight_test_suite name link)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/test_*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${name} ${sources})
  target_link_libraries(test_${name} PRIVATE ${link} GTest::gtest GTest::gtest_main geoflight_build_flags)
  target_compile_definitions(test_${name} PRIVATE
    GEOFLIGHT_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    GEOFLIGHT_UAV_SIM="$<TARGET_FILE:uav_sim>")
  gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ${name})
endfunction()

geoflight_test_suite(core geoflight::core)
geoflight_test_suite(world geoflight::world)
geoflight_test_suite(app geoflight::world)
if(TARGET test_app)
  add_dependencies(test_app uav_sim)
endif()

if(GEOFLIGHT_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
