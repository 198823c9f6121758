find_package(Catch2 2.13 REQUIRED)
include(Catch)

# ---- unit tests ------------------------------------------------------------------
add_executable(spool_tests
  ${SPOOL_COMPILED_DESIGN_SOURCE}  # first: the longest unit, started early
  support/catch_main.cpp
  support/allocation_guard.cpp
  reference/linear_core_reference.cpp
  units_test.cpp
  limits_test.cpp
  round_to_long_test.cpp
  block_test.cpp
  expected_test.cpp
  allocation_guard_test.cpp
  control/lowpass_test.cpp
  control/pid_test.cpp
  control/speed_controller_test.cpp
  control/conditional_integrator_test.cpp
  control/state_space_test.cpp
  control/lqr_test.cpp
  control/kalman_test.cpp
  control/pade_test.cpp
  control/imc_test.cpp
  linalg/zoh_test.cpp
  linalg/riccati_test.cpp
  turbo/fit_compressor_test.cpp
  turbo/fit_turbine_test.cpp
  turbo/models_test.cpp
  turbo/real_maps_test.cpp
  setpoint/setpoint_test.cpp
  compensator/compensator_test.cpp
  servo/servo_test.cpp
  compose/compose_test.cpp
  cascade/boost_controller_test.cpp
  cascade/boost_step_test.cpp
  maps/table_test.cpp
  maps/map_reader_test.cpp
  sim/step_response_test.cpp
  sim/rosenbrock_test.cpp
  sim/closed_loop_test.cpp
  plant/engine_test.cpp
  plant/engine_models_test.cpp
  plant/sensor_test.cpp
  plant/turbocharged_engine_test.cpp
  plant/boost_calibration_test.cpp
  detect/cusum_test.cpp
  safety/monitors_test.cpp
  safety/supervisor_test.cpp
  spectral/spectrum_test.cpp
  ident/ident_test.cpp
)
target_include_directories(spool_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spool_tests PRIVATE spool::spool Catch2::Catch2)
# The bundled compressor and turbine maps, read by the map-reader tests from the source tree.
target_compile_definitions(spool_tests PRIVATE SPOOL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
# The design functions compiled once, in the unit above (with the tests' own options).
target_compile_definitions(spool_tests PRIVATE SPOOL_EXTERN_DESIGN)
set_source_files_properties(${SPOOL_COMPILED_DESIGN_SOURCE} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# Every test translation unit sees Eigen's allocation check routed to the guard, first: as the
# first header of the precompiled one, which holds the third-party headers every unit parses
# (about 2 s of each unit's compile, docs/building.md "Compile time"). Catch's main and the
# design unit define their own macro before their first include, so they skip it and
# force-include the configuration themselves.
target_precompile_headers(spool_tests PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/support/eigen_config.hpp
  <catch2/catch.hpp> <Eigen/Dense> <unsupported/Eigen/MatrixFunctions>
  <boost/units/quantity.hpp> <boost/units/systems/si.hpp> <boost/units/cmath.hpp>)
set_source_files_properties(support/catch_main.cpp ${SPOOL_COMPILED_DESIGN_SOURCE} TARGET_DIRECTORY spool_tests PROPERTIES
  SKIP_PRECOMPILE_HEADERS ON COMPILE_OPTIONS "-include;${CMAKE_CURRENT_SOURCE_DIR}/support/eigen_config.hpp")
spool_warnings(spool_tests)
catch_discover_tests(spool_tests TEST_PREFIX "unit.")

# ---- compile-fail tests: the same source built once as _ok and once as _ko -------
function(spool_compile_fail_test name source expect)
  foreach(kind ok ko)
    add_library(failtest_${name}_${kind} OBJECT EXCLUDE_FROM_ALL ${source})
    target_link_libraries(failtest_${name}_${kind} PRIVATE spool::spool)
    spool_warnings(failtest_${name}_${kind})
  endforeach()
  target_compile_definitions(failtest_${name}_ko PRIVATE SPOOL_FAILTEST_KO)
  add_test(NAME failtest.${name}.ok
    COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target failtest_${name}_ok)
  add_test(NAME failtest.${name}.ko
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DTARGET=failtest_${name}_ko
            "-DEXPECT=${expect}" -P ${CMAKE_CURRENT_SOURCE_DIR}/failtest/check_build_fails.cmake)
  set_tests_properties(failtest.${name}.ko PROPERTIES WILL_FAIL TRUE)
  # Both builds write to the same build tree: never run them at the same time as each other.
  set_tests_properties(failtest.${name}.ok failtest.${name}.ko PROPERTIES RESOURCE_LOCK build_tree LABELS failtest)
endfunction()

spool_compile_fail_test(pressure_plus_temperature failtest/pressure_plus_temperature.cpp
  "operator\\+|invalid operands")
spool_compile_fail_test(block_without_reset failtest/block_without_reset.cpp
  "it must have `void reset\\(\\) noexcept`")
spool_compile_fail_test(cascade_unit_mismatch failtest/cascade_unit_mismatch.cpp
  "command and the inner block's reference are different quantities")
spool_compile_fail_test(cascade_scalar_mismatch failtest/cascade_scalar_mismatch.cpp
  "use different scalar types")
spool_compile_fail_test(boost_controller_missing_signal failtest/boost_controller_missing_signal.cpp
  "have no `turbo_speed`")
spool_compile_fail_test(boost_controller_missing_achievable failtest/boost_controller_missing_achievable.cpp
  "have no `air_flow_achievable`")
spool_compile_fail_test(boost_controller_signal_unit failtest/boost_controller_signal_unit.cpp
  "The signal `boost_pressure` must be a units::Pressure")
spool_compile_fail_test(engine_turbine_model failtest/engine_turbine_model.cpp
  "The turbine flow model must have `double tfp\\(Pi_t, TSP\\) const`")

# ---- the installed package, consumed as a user would -----------------------------
add_test(NAME package.install_and_consume
  COMMAND ${CMAKE_COMMAND}
    -DSPOOL_BINARY_DIR=${CMAKE_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/install_and_consume.cmake)
set_tests_properties(package.install_and_consume PROPERTIES LABELS package)

