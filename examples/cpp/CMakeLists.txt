# A program of your own that uses balloon: configure with
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=<where balloon is installed>
cmake_minimum_required(VERSION 3.22)
project(balloon_example_cpp LANGUAGES CXX)

find_package(balloon 0.2 CONFIG REQUIRED)

add_executable(rise rise.cpp)
target_compile_features(rise PRIVATE cxx_std_17)
target_link_libraries(rise PRIVATE balloon::balloon)
