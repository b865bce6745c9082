# examples/custom_model as an outside project: a model composed from outside the library, built against
# an installed tms (cmake -S examples/custom_model -B build-custom -DCMAKE_PREFIX_PATH=<tms prefix>).
#   tms_custom_model        the model run on a small damp powder (checks its own closed form)
#   tms_custom_model_bench  its step timed on the shared 20k bed (needs tms's component benchmark)
# Inside the tms tree, examples/CMakeLists.txt builds main.cpp as build/bin/tms-custom-model instead;
# the test tms_install_consumer builds this project against a fresh install.
cmake_minimum_required(VERSION 3.21)
project(tms_custom_model LANGUAGES CXX)

find_package(tms 0.1 REQUIRED COMPONENTS openmp OPTIONAL_COMPONENTS benchmark)

add_executable(tms_custom_model main.cpp)
target_link_libraries(tms_custom_model PRIVATE tms::openmp)

if(tms_benchmark_FOUND)
  add_executable(tms_custom_model_bench bench/bench_custom_model.cpp)
  target_link_libraries(tms_custom_model_bench PRIVATE tms::openmp tms::benchmark)
endif()
