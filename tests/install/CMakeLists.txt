# The same program through the installed CMake package (find_package).
cmake_minimum_required(VERSION 3.16)
project(glissando_f0_check LANGUAGES C)
find_package(glissando 0.1 REQUIRED)
add_executable(f0_check f0_check.c)
target_link_libraries(f0_check PRIVATE glissando::glissando m)
