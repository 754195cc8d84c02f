# A robot driver of your own, on the installed engine only (docs/install.md):
#   cmake -S examples/real_robot -B /tmp/rr -DCMAKE_PREFIX_PATH=PREFIX && cmake --build /tmp/rr
#   /tmp/rr/real_robot PREFIX/share/ersa/scenarios/programs/dip_or_place.json dip place
cmake_minimum_required(VERSION 3.25)
project(ersa_real_robot LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(ersa 0.1 REQUIRED COMPONENTS core)

add_executable(real_robot main.cpp)
target_link_libraries(real_robot PRIVATE ersa::core)
