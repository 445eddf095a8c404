# Consumer used by install_consumer.cmake: compiles one translation unit that includes every
# installed geoflight::core header, linked with geoflight::core only. Its depfile is the
# header closure the install test inspects for FCL/OctoMap/yaml-cpp headers.
cmake_minimum_required(VERSION 3.22)
project(geoflight_core_headers LANGUAGES CXX)

find_package(geoflight REQUIRED COMPONENTS core)
if(NOT EXISTS "${GEOFLIGHT_CORE_HEADERS_FILE}")
  message(FATAL_ERROR "pass -DGEOFLIGHT_CORE_HEADERS_FILE=<file listing the headers, one per line>")
endif()
file(STRINGS "${GEOFLIGHT_CORE_HEADERS_FILE}" GEOFLIGHT_CORE_HEADERS)

set(tu "${CMAKE_CURRENT_BINARY_DIR}/all_core_headers.cpp")
set(text "// Generated: every installed geoflight::core header.\n")
foreach(h IN LISTS GEOFLIGHT_CORE_HEADERS)
  string(APPEND text "#include \"${h}\"\n")
endforeach()
string(APPEND text "int main() { return 0; }\n")
file(WRITE "${tu}" "${text}")

add_executable(all_core_headers "${tu}")
target_link_libraries(all_core_headers PRIVATE geoflight::core)
