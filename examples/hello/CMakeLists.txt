# A project that uses an installed tpg: cmake -S examples/hello -B build-hello -DCMAKE_PREFIX_PATH=PREFIX
cmake_minimum_required(VERSION 3.25)
project(tpg_hello LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(tpg REQUIRED)
add_executable(hello main.cpp)
target_link_libraries(hello PRIVATE tpg::tpg)
