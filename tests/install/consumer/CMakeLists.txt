# A project outside the tree that uses an installed Tessera through find_package.
cmake_minimum_required(VERSION 3.25)
project(tessera_consumer LANGUAGES CXX)
find_package(tessera REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE tessera::tessera tessera::io)
