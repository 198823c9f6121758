# The composed boost controller cross-compiled for an ARM Cortex-M4F (168 MHz class ECU core),
# freestanding, with Debian's gcc-arm-none-eabi and newlib:
#   cmake -S benchmarks/cortex_m4 -B build/cortex-m4      (toolchain.cmake is the default toolchain)
#   cmake --build build/cortex-m4 --target cortex_m4_report
# `spool_m4.elf` is an image for qemu-system-arm -M mps2-an386; report.py reads its link map
# and disassembly for the sizes and the stack, and runs it under qemu when qemu is there.
cmake_minimum_required(VERSION 3.25)
if(NOT CMAKE_TOOLCHAIN_FILE)
  set(CMAKE_TOOLCHAIN_FILE ${CMAKE_CURRENT_SOURCE_DIR}/toolchain.cmake)
endif()
project(spool_cortex_m4 CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE MinSizeRel)  # -Os, as ECU code is usually built
endif()
get_filename_component(SPOOL_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

# Boost.Units from the host's /usr/include/boost, without the host's C library headers.
find_path(SPOOL_EIGEN_DIR Eigen/Dense PATHS /usr/include/eigen3 NO_CMAKE_FIND_ROOT_PATH REQUIRED)
find_path(SPOOL_BOOST_PARENT boost/units/quantity.hpp PATHS /usr/include NO_CMAKE_FIND_ROOT_PATH REQUIRED)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/boost_only)
file(CREATE_LINK ${SPOOL_BOOST_PARENT}/boost ${CMAKE_CURRENT_BINARY_DIR}/boost_only/boost SYMBOLIC)

set(warnings -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Werror)
# controller_step.cpp first: the step's inline functions are attributed to its object
add_executable(spool_m4 controller_step.cpp main.cpp)
set_target_properties(spool_m4 PROPERTIES SUFFIX .elf)
target_include_directories(spool_m4 PRIVATE ${SPOOL_ROOT}/include ${SPOOL_ROOT}/benchmarks)
target_include_directories(spool_m4 SYSTEM PRIVATE ${SPOOL_EIGEN_DIR} ${CMAKE_CURRENT_BINARY_DIR}/boost_only)
# -Wno-psabi: GCC notes that Eigen's complex kernels pass arguments as GCC 7.1 changed it; one compiler builds it all
set(SPOOL_M4_EXTRA_FLAGS "" CACHE STRING "Further compiler flags for the image, e.g. -fno-math-errno (the toolchain's own stay)")
separate_arguments(spool_m4_extra UNIX_COMMAND "${SPOOL_M4_EXTRA_FLAGS}")
target_compile_options(spool_m4 PRIVATE ${warnings} -Wno-psabi -fstack-usage ${spool_m4_extra})
target_link_options(spool_m4 PRIVATE --specs=nano.specs --specs=nosys.specs -nostartfiles
                    -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/spool_m4.map)
set_target_properties(spool_m4 PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)

find_program(PYTHON3 python3 REQUIRED)
add_custom_target(cortex_m4_report
  COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/report.py
          --elf $<TARGET_FILE:spool_m4> --map ${CMAKE_CURRENT_BINARY_DIR}/spool_m4.map
          --objdump ${CMAKE_OBJDUMP} --nm ${CMAKE_NM} --entry spool_controller_step --object spool_controller
          --budget ${CMAKE_CURRENT_SOURCE_DIR}/budget.tsv
  DEPENDS spool_m4
  USES_TERMINAL)
