# A project of its own using the installed core:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-consumer
cmake_minimum_required(VERSION 3.22)
project(nurbs_consumer LANGUAGES CXX)
find_package(nurbs_interp 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE nurbs::core)
