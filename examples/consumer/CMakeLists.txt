# A program that uses an installed vsonar: find_package(vsonar) and link.
cmake_minimum_required(VERSION 3.16)
project(vsonar_consumer LANGUAGES CXX)
find_package(vsonar 0.2 REQUIRED)
add_executable(vsonar_consumer main.cpp)
target_link_libraries(vsonar_consumer PRIVATE vsonar::vsonar vsonar::io)
