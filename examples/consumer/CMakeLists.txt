# A project of its own that uses the installed depostress package (docs/user-guide.md "Using
# depostress as a library"). Build it against an install prefix:
#   cmake --install build --prefix /tmp/depostress
#   cmake -S examples/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=/tmp/depostress && cmake --build /tmp/consumer
cmake_minimum_required(VERSION 3.22)
project(depostress_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(depostress 0.1 REQUIRED COMPONENTS core)

add_executable(point_loads point_loads.cpp)
target_link_libraries(point_loads PRIVATE depostress::core)
