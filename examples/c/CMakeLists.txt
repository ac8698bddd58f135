# A C program that uses balloon's C interface: configure with
#   cmake -S examples/c -B build-example-c -DCMAKE_PREFIX_PATH=<where balloon is installed>
cmake_minimum_required(VERSION 3.22)
project(balloon_example_c LANGUAGES C)

find_package(balloon 0.2 CONFIG REQUIRED)

add_executable(rise_c rise.c)
set_target_properties(rise_c PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_link_libraries(rise_c PRIVATE balloon::balloon_c)
