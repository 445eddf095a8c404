# ctest `firmware_m7` (label firmware): cross-builds examples/firmware_m7 for a Cortex-M7 with
# cmake/toolchains/cortex-m7.cmake, prints the sizes of the image and of the controller,
# allocator and estimator objects, and flies it under QEMU's mps2-an500. It passes when the
# firmware exits 0 (final position error below 1 cm with the float and with the double
# controller, as on the host) and both estimates of the payload-carrying ArDrone's mass are
# 1.82 kg within 2 g.
#   cmake -DSOURCE_DIR=<repo> -DWORK_DIR=<scratch> -P run_m7.cmake
# Without the cross toolchain or QEMU it prints "geoflight-firmware-skip" (ctest: skipped);
# ./scripts/test.sh installs both.
cmake_minimum_required(VERSION 3.22)
foreach(tool arm-none-eabi-g++ arm-none-eabi-size qemu-system-arm)
  find_program(found_${tool} ${tool})
  if(NOT found_${tool})
    message("geoflight-firmware-skip: ${tool} not found (Debian: gcc-arm-none-eabi "
            "libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm)")
    return()
  endif()
endforeach()

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
run("configure" ${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/firmware_m7" -B "${WORK_DIR}"
    -DCMAKE_TOOLCHAIN_FILE=${SOURCE_DIR}/cmake/toolchains/cortex-m7.cmake -DCMAKE_BUILD_TYPE=Release)
run("build" ${CMAKE_COMMAND} --build "${WORK_DIR}")

file(GLOB objects "${WORK_DIR}/CMakeFiles/size_probes_*.dir/size_*.obj")
run("arm-none-eabi-size" ${found_arm-none-eabi-size} "${WORK_DIR}/firmware_m7.elf" ${objects})
message("${run_output}")

# -icount shift=0: the virtual clock advances 1 ns per instruction, so SysTick counts them.
execute_process(
  COMMAND ${found_qemu-system-arm} -machine mps2-an500 -nographic -monitor none -serial none
          -semihosting-config enable=on,target=native -icount shift=0 -kernel "${WORK_DIR}/firmware_m7.elf"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 300)
set(out "${out}${err}")  # semihosted text arrives on stderr or stdout, by QEMU version
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "firmware_m7 under QEMU exited ${rc} (0: final position error below 1 cm)")
endif()
if(NOT out MATCHES "estimated mass after 3 s of hover ([0-9]+) g \\(float\\), ([0-9]+) g \\(double\\)")
  message(FATAL_ERROR "firmware_m7 printed no mass estimates")
endif()
foreach(grams ${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
  if(grams LESS 1818 OR grams GREATER 1822)
    message(FATAL_ERROR "firmware_m7 estimated ${grams} g, expected 1820 +- 2 g (1.52 kg + 0.3 kg payload)")
  endif()
endforeach()
