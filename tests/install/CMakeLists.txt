# A tiny outside project: what a user writes to use an installed tms. Built and run by the ctest test
# tms_install_consumer (cmake/TmsInstallCheck.cmake) against a fresh install prefix.
cmake_minimum_required(VERSION 3.21)
project(tms_consumer LANGUAGES CXX)

find_package(tms 0.1 REQUIRED COMPONENTS openmp)

add_executable(tms_consumer main.cpp)
target_link_libraries(tms_consumer PRIVATE tms::openmp)
