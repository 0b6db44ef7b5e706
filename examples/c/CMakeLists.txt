# The C example against both builds of the controller.  Built from the
# top-level CMakeLists.txt, or alone against an installed package:
#   cmake -S examples/c -B build-example -DCMAKE_PREFIX_PATH=PREFIX
cmake_minimum_required(VERSION 3.16)
project(wmr_asmc_example_c LANGUAGES C)

if(NOT TARGET wmr_asmc::controller)
  find_package(wmr_asmc 0.1 REQUIRED)
  enable_testing()
endif()

foreach(library controller controller_float)
  add_executable(example_c_${library} main.c)
  set_target_properties(example_c_${library} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
  target_link_libraries(example_c_${library} PRIVATE wmr_asmc::${library})
  add_test(NAME example_c_${library} COMMAND example_c_${library})
endforeach()
