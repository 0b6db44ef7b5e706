# The C++ example against both builds of the controller.  Built from the
# top-level CMakeLists.txt, or alone against an installed package:
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=PREFIX
cmake_minimum_required(VERSION 3.16)
project(wmr_asmc_example_cpp LANGUAGES CXX)

if(NOT TARGET wmr_asmc::controller)
  find_package(wmr_asmc 0.1 REQUIRED)
  enable_testing()
endif()

foreach(library controller controller_float)
  add_executable(example_cpp_${library} main.cpp)
  set_target_properties(example_cpp_${library} PROPERTIES CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON)
  target_link_libraries(example_cpp_${library} PRIVATE wmr_asmc::${library})
  add_test(NAME example_cpp_${library} COMMAND example_cpp_${library})
endforeach()
