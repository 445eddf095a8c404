# Consumer used by install_consumer.cmake: links the installed static geoflight::world (all
# components, so every private dependency of the archive must be found by the package config),
# loads a scenario from the installed data directory and flies it for one simulated second.
cmake_minimum_required(VERSION 3.22)
project(geoflight_world_consumer LANGUAGES CXX)

find_package(geoflight REQUIRED)
add_executable(world_consumer main.cpp)
target_link_libraries(world_consumer PRIVATE geoflight::world)
