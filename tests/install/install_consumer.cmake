# ctest `install_consumer` (label install), run as
#   cmake -DBUILD_DIR=<geoflight build> -DSOURCE_DIR=<geoflight source> -DWORK_DIR=<scratch>
#         [-DCXX_COMPILER=<c++>] [-DBUILD_TYPE=Release] -P install_consumer.cmake
#
# 1. `cmake --install BUILD_DIR --prefix WORK_DIR/prefix`, and the installed layout.
# 2. The installed geoflight::core headers (core, math, state, model, control, estimation, planning,
#    trajectory, sim) include no FCL, OctoMap, yaml-cpp, Embree, tinyobjloader or CLI11
#    header.
# 3. examples/fixed_rate_loop is configured against the prefix alone (CMAKE_PREFIX_PATH),
#    built and run (exit 0: final error below 1 cm); its compile commands hold no include path
#    of those libraries and its compiler depfile (the header closure) none of their headers.
# 4. The same closure check for one translation unit including every installed core header.
# 5. A geoflight::world consumer links the installed static archive and flies a scenario, the
#    installed uav_sim flies the installed free_flight.yaml, and the installed plot script
#    plots it (when /usr/bin/python3 has matplotlib, numpy and yaml).
cmake_minimum_required(VERSION 3.22)

foreach(v BUILD_DIR SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "install_consumer.cmake: -D${v}=... is required")
  endif()
endforeach()
if(NOT BUILD_TYPE)
  set(BUILD_TYPE Release)
endif()
set(prefix "${WORK_DIR}/prefix")
set(here "${CMAKE_CURRENT_LIST_DIR}")
# What a geoflight::core consumer must never see: the world layer's third-party libraries.
set(forbidden "fcl|octomap|octomath|yaml-cpp|yaml_cpp|embree|tinyobj|tiny_obj_loader|CLI11|CLI/")

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

# run(<what> [OUTPUT <var>] [ENV <k=v>...] COMMAND <cmd...>): fails the test with the output.
function(run what)
  cmake_parse_arguments(R "" "OUTPUT" "COMMAND;ENV" ${ARGN})
  set(cmd ${R_COMMAND})
  if(R_ENV)
    set(cmd "${CMAKE_COMMAND}" -E env ${R_ENV} ${R_COMMAND})
  endif()
  execute_process(COMMAND ${cmd} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " shown "${cmd}")
    message(FATAL_ERROR "${what} failed (exit ${rc}):\n  ${shown}\n${out}\n${err}")
  endif()
  message(STATUS "ok: ${what}")
  if(R_OUTPUT)
    set(${R_OUTPUT} "${out}${err}" PARENT_SCOPE)
  endif()
endfunction()

set(consumer_args -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_EXPORT_COMPILE_COMMANDS=ON
                  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
if(CXX_COMPILER)
  list(APPEND consumer_args -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
endif()

# configure_and_build(<name> <source dir> [cmake args...]): into WORK_DIR/<name>, and checks
# that geoflight was found in the prefix, not in a build tree or elsewhere on the system.
function(configure_and_build name src)
  run("configure ${name} against the install" COMMAND "${CMAKE_COMMAND}" -S "${src}" -B "${WORK_DIR}/${name}"
      ${consumer_args} ${ARGN})
  file(STRINGS "${WORK_DIR}/${name}/CMakeCache.txt" dir_line REGEX "^geoflight_DIR:")
  string(REGEX REPLACE "^[^=]*=" "" found_dir "${dir_line}")
  file(REAL_PATH "${prefix}" real_prefix)
  if(EXISTS "${found_dir}")
    file(REAL_PATH "${found_dir}" found_dir)
  endif()
  string(FIND "${found_dir}" "${real_prefix}/" at)
  if(NOT at EQUAL 0)
    message(FATAL_ERROR "${name}: geoflight was found at '${found_dir}', not in the install prefix ${prefix}")
  endif()
  run("build ${name}" COMMAND "${CMAKE_COMMAND}" --build "${WORK_DIR}/${name}")
endfunction()

# check_core_closure(<name>): no include path and no header of the forbidden libraries.
function(check_core_closure name)
  file(READ "${WORK_DIR}/${name}/compile_commands.json" commands)
  if(commands MATCHES "(-I|-isystem )[^ \"]*(${forbidden})")
    message(FATAL_ERROR "${name}: a compile command has a world-layer include path (${CMAKE_MATCH_0}):\n${commands}")
  endif()
  file(GLOB_RECURSE depfiles "${WORK_DIR}/${name}/CMakeFiles/*.o.d")
  if(NOT depfiles)
    message(FATAL_ERROR "${name}: no compiler depfile (*.o.d) to read the header closure from")
  endif()
  foreach(d IN LISTS depfiles)
    file(READ "${d}" deps)
    string(REGEX MATCHALL "[^ \\\\\n]*(${forbidden})[^ \\\\\n]*" bad "${deps}")
    if(bad)
      list(REMOVE_DUPLICATES bad)
      string(REPLACE ";" "\n  " bad "${bad}")
      message(FATAL_ERROR "${name}: geoflight::core pulled in world-layer headers:\n  ${bad}")
    endif()
    string(FIND "${deps}" "${prefix}/include/geoflight/" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "${name}: ${d} lists no header of ${prefix}/include/geoflight: not the installed headers")
    endif()
  endforeach()
  message(STATUS "ok: ${name}: header closure and include paths free of world-layer libraries")
endfunction()

# ---- 1. install ---------------------------------------------------------------------------
run("cmake --install ${BUILD_DIR} --prefix ${prefix}" COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}")
file(GLOB_RECURSE config "${prefix}/*/geoflightConfig.cmake")
file(GLOB_RECURSE archive "${prefix}/*/libgeoflight_world.a" "${prefix}/*/libgeoflight_world.so")
foreach(f "${prefix}/include/geoflight/control/geometric_controller.hpp" "${prefix}/bin/uav_sim"
          "${prefix}/share/geoflight/free_flight.yaml" "${prefix}/share/geoflight/meshes"
          "${prefix}/share/geoflight/plot_flight.py" "${prefix}/share/geoflight/flight_viewer.py"
          "${prefix}/share/geoflight/flight_viewer.html" "${prefix}/share/geoflight/flight_animation.py")
  if(NOT EXISTS "${f}")
    message(FATAL_ERROR "the install lacks ${f}")
  endif()
endforeach()
if(NOT config OR NOT archive)
  message(FATAL_ERROR "the install lacks geoflightConfig.cmake or libgeoflight_world (found: '${config}' '${archive}')")
endif()
get_filename_component(config_dir "${config}" DIRECTORY)
foreach(f geoflightConfigVersion.cmake geoflightTargets.cmake)
  if(NOT EXISTS "${config_dir}/${f}")
    message(FATAL_ERROR "the install lacks ${config_dir}/${f}")
  endif()
endforeach()
message(STATUS "ok: installed layout (${config})")

# ---- 2. core headers include no world-layer library ---------------------------------------
set(core_dirs core math state model control estimation planning trajectory sim)
set(core_headers "")
foreach(d IN LISTS core_dirs)
  file(GLOB_RECURSE hs RELATIVE "${prefix}/include" "${prefix}/include/geoflight/${d}/*.hpp" "${prefix}/include/geoflight/${d}/*.h")
  list(APPEND core_headers ${hs})
endforeach()
list(SORT core_headers)
if(NOT core_headers)
  message(FATAL_ERROR "no geoflight::core headers under ${prefix}/include/geoflight")
endif()
set(offenders "")
set(layering "")
foreach(h IN LISTS core_headers)
  file(STRINGS "${prefix}/include/${h}" includes REGEX "^[ \t]*#[ \t]*include")
  foreach(line IN LISTS includes)
    if(line MATCHES "[<\"](${forbidden})")
      list(APPEND offenders "${h}: ${line}")
    endif()
    if(line MATCHES "geoflight/(world|scenario|sensors|mapping|io|runner)/")
      list(APPEND layering "${h}: ${line}")
    endif()
  endforeach()
endforeach()
if(offenders)
  string(REPLACE ";" "\n  " offenders "${offenders}")
  message(FATAL_ERROR "geoflight::core headers include world-layer libraries:\n  ${offenders}")
endif()
if(layering)
  # Not (yet) fatal: such a header still compiles on Eigen alone, but it declares functions
  # that only geoflight::world defines, so a core-only consumer cannot use it.
  string(REPLACE ";" "\n  " layering "${layering}")
  message(WARNING "headers in geoflight::core folders include world-layer geoflight headers:\n  ${layering}")
endif()
list(LENGTH core_headers n)
message(STATUS "ok: ${n} installed core headers include no ${forbidden}")

# ---- 3. the example, against the install --------------------------------------------------
configure_and_build(fixed_rate_loop "${SOURCE_DIR}/examples/fixed_rate_loop" "-DCMAKE_CXX_FLAGS=-Werror")
check_core_closure(fixed_rate_loop)
run("run examples/fixed_rate_loop (final error < 1 cm)" OUTPUT out COMMAND "${WORK_DIR}/fixed_rate_loop/fixed_rate_loop")
message(STATUS "${out}")

# ---- 4. every core header, in one translation unit ----------------------------------------
string(REPLACE ";" "\n" list_text "${core_headers}")
file(WRITE "${WORK_DIR}/core_headers.txt" "${list_text}\n")
configure_and_build(core_headers "${here}/core_headers" "-DGEOFLIGHT_CORE_HEADERS_FILE=${WORK_DIR}/core_headers.txt")
check_core_closure(core_headers)

# ---- 5. the world layer and the installed app ---------------------------------------------
configure_and_build(world_consumer "${here}/world_consumer")
run("world consumer flies the installed free_flight.yaml" OUTPUT out
    COMMAND "${WORK_DIR}/world_consumer/world_consumer" "${prefix}/share/geoflight/free_flight.yaml")
message(STATUS "${out}")
run("installed uav_sim flies the installed free_flight.yaml"
    ENV "GEOFLIGHT_DATA_DIR=${prefix}/share/geoflight"
    COMMAND "${prefix}/bin/uav_sim" --scenario free_flight.yaml --out "${WORK_DIR}/uav_sim_out" --quiet)
if(NOT EXISTS "${WORK_DIR}/uav_sim_out/summary.json")
  message(FATAL_ERROR "installed uav_sim wrote no summary.json")
endif()
# The installed plot script finds the installed data (meshes) next to itself.
find_program(python3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(python3)
  execute_process(COMMAND "${python3}" -c "import matplotlib, numpy, yaml" RESULT_VARIABLE no_plot_deps
                  OUTPUT_QUIET ERROR_QUIET)
endif()
if(python3 AND NOT no_plot_deps)
  run("installed plot_flight.py plots the installed uav_sim's output"
      COMMAND "${python3}" "${prefix}/share/geoflight/plot_flight.py" "${WORK_DIR}/uav_sim_out")
  if(NOT EXISTS "${WORK_DIR}/uav_sim_out/plots/top_view.png")
    message(FATAL_ERROR "installed plot_flight.py wrote no plots/top_view.png")
  endif()
  # The viewer from the installed template, when three.js (libjs-three) is there to inline.
  if(EXISTS /usr/share/javascript/three/build/three.min.js AND NOT EXISTS "${WORK_DIR}/uav_sim_out/plots/viewer.html")
    message(FATAL_ERROR "installed plot_flight.py wrote no plots/viewer.html")
  endif()
else()
  message(STATUS "skipped: the plot script (no /usr/bin/python3 with matplotlib, numpy and yaml)")
endif()
message(STATUS "install_consumer: all checks passed")
