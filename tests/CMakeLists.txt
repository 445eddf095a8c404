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
