# A downstream project as a user writes it: grainkit found through its installed CMake
# package (scripts/install.sh PREFIX; configure with -DCMAKE_PREFIX_PATH=PREFIX), the C smoke
# test linked to grainkit::grainkit and a C++ example to grainkit::cpp.
cmake_minimum_required(VERSION 3.16)
project(grainkit_consumer C CXX)
find_package(grainkit 0.1 CONFIG REQUIRED)
message(STATUS "grainkit ${grainkit_VERSION} (ABI ${grainkit_ABI_VERSION}) from ${grainkit_DIR}")
add_executable(consumer_c ../c_smoke.c)
target_include_directories(consumer_c PRIVATE ..)
target_link_libraries(consumer_c PRIVATE grainkit::grainkit)
add_executable(consumer_cpp ../../../bindings/cpp/examples/generate_grains.cpp)
target_link_libraries(consumer_cpp PRIVATE grainkit::cpp)
