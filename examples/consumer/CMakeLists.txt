# A project that uses an installed fastshade:
#   cmake -S examples/consumer -B build/consumer -DCMAKE_PREFIX_PATH=/usr/local
cmake_minimum_required(VERSION 3.25)
project(fastshade_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(fastshade REQUIRED)
add_executable(render_model ../render_model.cc)
target_link_libraries(render_model PRIVATE fastshade::fastshade)
