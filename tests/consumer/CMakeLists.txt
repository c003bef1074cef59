# SPDX-License-Identifier: MIT
# A tiny outside project: how people use the library (find_package + tessera::tessera).
cmake_minimum_required(VERSION 3.20)
project(tessera_consumer LANGUAGES CXX)
find_package(tessera REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE tessera::tessera)
