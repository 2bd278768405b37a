# A downstream project that uses an installed hhpso, as a user would:
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=<hhpso install prefix>
#   cmake --build build-example && build-example/app examples/cpp/scenario.json
cmake_minimum_required(VERSION 3.16)
project(hhpso_example LANGUAGES CXX)

find_package(hhpso REQUIRED)

add_executable(app main.cpp)
target_link_libraries(app hhpso::hhpso)
