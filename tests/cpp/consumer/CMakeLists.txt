# A separate C++ project that uses the installed greenwater library, as another code would.
cmake_minimum_required(VERSION 3.21)
project(greenwater_consumer LANGUAGES CXX)
find_package(greenwater 0.1 REQUIRED)
add_executable(greenwater_consumer main.cpp)
target_link_libraries(greenwater_consumer PRIVATE greenwater::core)
