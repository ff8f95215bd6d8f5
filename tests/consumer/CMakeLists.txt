# A program outside the tree that uses the installed frustra package.
cmake_minimum_required(VERSION 3.25)
project(frustra_consumer LANGUAGES CXX)
find_package(frustra 0.1 REQUIRED CONFIG)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE frustra::frustra)
