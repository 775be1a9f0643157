# A project outside the dunes tree that uses an installed dunes: find_package(dunes) and the BMI.
# Built and run by tests/install_consumer/check_install.sh (the ctest entry install_consumer).
cmake_minimum_required(VERSION 3.25)
project(dunes_install_consumer LANGUAGES CXX)

find_package(dunes 0.1 REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE dunes::core)
