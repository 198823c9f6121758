cmake_minimum_required(VERSION 3.25)
project(spool
  VERSION 0.1.0
  DESCRIPTION "Header-only model-based turbocharger boost control"
  LANGUAGES CXX)

option(SPOOL_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(SPOOL_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
option(SPOOL_BUILD_BENCHMARKS "Build the benchmarks and the instruction-count harness" ${PROJECT_IS_TOP_LEVEL})

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(SpoolWarnings)

# Both come from Debian packages (libeigen3-dev, libboost-dev); nothing is downloaded.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)

add_library(spool INTERFACE)
add_library(spool::spool ALIAS spool)
target_compile_features(spool INTERFACE cxx_std_20)
target_include_directories(spool INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(spool INTERFACE Eigen3::Eigen Boost::headers)

# ---- install and package ------------------------------------------------------
set(SPOOL_CMAKE_DIR "${CMAKE_INSTALL_DATADIR}/cmake/spool")
install(DIRECTORY include/spool TYPE INCLUDE)
install(TARGETS spool EXPORT spoolTargets)
install(EXPORT spoolTargets NAMESPACE spool:: DESTINATION "${SPOOL_CMAKE_DIR}")
configure_package_config_file(cmake/spoolConfig.cmake.in
  "${PROJECT_BINARY_DIR}/spoolConfig.cmake"
  INSTALL_DESTINATION "${SPOOL_CMAKE_DIR}")
write_basic_package_version_file("${PROJECT_BINARY_DIR}/spoolConfigVersion.cmake"
  COMPATIBILITY SameMajorVersion
  ARCH_INDEPENDENT)
install(FILES
  "${PROJECT_BINARY_DIR}/spoolConfig.cmake"
  "${PROJECT_BINARY_DIR}/spoolConfigVersion.cmake"
  DESTINATION "${SPOOL_CMAKE_DIR}")
install(FILES LICENSE DESTINATION "${CMAKE_INSTALL_DATADIR}/doc/spool")

# ---- everything below is for working on spool itself --------------------------
# The project's programs compile the design-time functions once per program instead of once
# in every translation unit that designs something: each unit is built with SPOOL_EXTERN_DESIGN
# and this one unit instantiates them (spool/detail/design_instance.hpp; docs/building.md,
# "Compile time"). The tests compile the same unit with their own options.
set(SPOOL_COMPILED_DESIGN_SOURCE ${PROJECT_BINARY_DIR}/spool_compiled_design.cpp)
file(CONFIGURE OUTPUT ${SPOOL_COMPILED_DESIGN_SOURCE}
  CONTENT "#define SPOOL_INSTANTIATE_DESIGN\n#include \"spool/compiled_design.hpp\"\n")
# a unity build must not merge it with units that included spool headers before it
set_source_files_properties(${SPOOL_COMPILED_DESIGN_SOURCE} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
if(SPOOL_BUILD_EXAMPLES OR SPOOL_BUILD_BENCHMARKS)
  add_library(spool_compiled_design STATIC ${SPOOL_COMPILED_DESIGN_SOURCE})
  target_link_libraries(spool_compiled_design PUBLIC spool::spool)
  target_compile_definitions(spool_compiled_design PUBLIC SPOOL_EXTERN_DESIGN)
  spool_warnings(spool_compiled_design)
endif()
if(SPOOL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SPOOL_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(SPOOL_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
