# libFuzzer targets for the file loaders (clang only, -DGEOFLIGHT_FUZZ=ON). Best configured
# with the `fuzz` preset, which adds ASan+UBSan (GEOFLIGHT_SANITIZE=ON) so that memory errors
# are reported, not just crashes. Each target is a ctest test labelled `fuzz` that fuzzes for
# 60 s from the seed corpus; scripts/test.sh excludes the label. Run them with
#   ctest --preset fuzz            (or: ctest -L fuzz in the build directory)
# A finding is written to the build directory as crash-<sha1> / timeout-<sha1> / oom-<sha1>;
# replay it with `tests/fuzz/fuzz_<name> <file>`.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "GEOFLIGHT_FUZZ needs clang++ (libFuzzer): the fuzz targets are not built")
  return()
endif()

# Coverage feedback has to come from the code under test, not only from the harness: the
# library is compiled with libFuzzer's instrumentation (but without its main) in this build.
target_compile_options(geoflight_world PRIVATE -fsanitize=fuzzer-no-link)

set(GEOFLIGHT_FUZZ_SECONDS 60 CACHE STRING "How long each ctest fuzz run lasts (s)")

# geoflight_fuzz_target(name seed_dir...): fuzz_<name> from fuzz_<name>.cpp, and a ctest
# test of that name. New inputs go to a corpus directory in the build tree; the committed
# seeds (tests/fuzz/corpus/<name>) and any extra seed directories are only read.
function(geoflight_fuzz_target name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE geoflight::world geoflight_build_flags)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus_${name})
  file(MAKE_DIRECTORY ${work})
  add_test(NAME fuzz_${name}
    COMMAND fuzz_${name} -max_total_time=${GEOFLIGHT_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
            -print_final_stats=1 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/
            ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${ARGN})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 600
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
endfunction()

geoflight_fuzz_target(scenario ${PROJECT_SOURCE_DIR}/data)
geoflight_fuzz_target(mesh)
