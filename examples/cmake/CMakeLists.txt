# A C++ solver using an installed aerorom through its CMake package:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<aerorom prefix> && cmake --build build
# consumer_runtime links aerorom::runtime only (HDF5 and the C++ runtime at load time);
# consumer_toolchain links the whole toolchain (aerorom::aerorom, needs Ceres) when it is there.
cmake_minimum_required(VERSION 3.20)
project(aerorom_cmake_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(aerorom 0.1 REQUIRED COMPONENTS runtime OPTIONAL_COMPONENTS toolchain)

add_executable(consumer_runtime consumer.cpp)
target_link_libraries(consumer_runtime PRIVATE aerorom::runtime)

if(aerorom_toolchain_FOUND)
  add_executable(consumer_toolchain consumer.cpp)
  target_compile_definitions(consumer_toolchain PRIVATE CONSUMER_TOOLCHAIN=1)
  target_link_libraries(consumer_toolchain PRIVATE aerorom::aerorom)
endif()
