find_package(benchmark 1.7 REQUIRED)

# ---- Google Benchmark: wall time, for information (this machine is shared) ----------
add_executable(spool_benchmarks
  control_bench.cpp
  turbo_bench.cpp
  compensator_bench.cpp
  actuator_bench.cpp
  engine_bench.cpp
  cascade_bench.cpp
  safety_bench.cpp
)
target_link_libraries(spool_benchmarks PRIVATE spool::spool spool_compiled_design benchmark::benchmark_main)
target_include_directories(spool_benchmarks PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
spool_warnings(spool_benchmarks)

# ---- the whole controller step written by hand in C, counted beside the composed one ---
# C11, at the same -O2 as the cases below. Its results are checked against the C++ ones to the bit, so neither
# may fuse a multiply and an add the other does not: ISO C11 does not (-ffp-contract=off),
# and the C++ side is built for plain x86-64, which has no FMA to fuse into; a build for a
# core with FMA must set -ffp-contract=off on both.
enable_language(C)
add_library(spool_c_reference STATIC c_reference/boost_controller.c)
set_target_properties(spool_c_reference PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(spool_c_reference PRIVATE -O2 -ffp-contract=off)
target_compile_definitions(spool_c_reference PRIVATE NDEBUG)
spool_warnings(spool_c_reference)
find_library(SPOOL_LIBM m REQUIRED)
target_link_libraries(spool_c_reference PUBLIC ${SPOOL_LIBM})

# ---- instruction counts under callgrind: the gated figures -------------------------
# Counts are always taken on -O2 code, the benchmark build's optimisation, whatever the
# preset; the committed budget is for g++ 12 on x86-64.
# The cases' program, built twice: spool_icount, whose step loops callgrind counts, and
# spool_step_timing (SPOOL_STEP_TIMING), which times the same cases step by step
# (median, 99.99th percentile and maximum: wall-clock figures for docs/performance.md, never a gate).
# Both stay header-only (no spool_compiled_design): with the design functions compiled
# elsewhere, g++ inlines differently in the cases' units, and 11 simple cases counted 1 to 3
# instructions more. The gated figures are those of a plain header-only build, and the timing
# program times the code that is counted.
find_path(VALGRIND_INCLUDE_DIR valgrind/callgrind.h REQUIRED)
function(spool_cases_program target)
  add_executable(${target} icount/icount_main.cpp icount/engine_case.cpp icount/closed_loop_case.cpp
    icount/boost_controller_case.cpp icount/supervised_case.cpp)
  target_link_libraries(${target} PRIVATE spool::spool benchmark::benchmark spool_c_reference)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(${target} SYSTEM PRIVATE ${VALGRIND_INCLUDE_DIR})
  target_compile_options(${target} PRIVATE -O2)
  target_compile_definitions(${target} PRIVATE NDEBUG ${ARGN})
  spool_warnings(${target})
endfunction()
spool_cases_program(spool_icount)
spool_cases_program(spool_step_timing SPOOL_STEP_TIMING)
add_custom_target(step_timing
  COMMAND spool_step_timing --out ${CMAKE_CURRENT_BINARY_DIR}/step_timing.json
  DEPENDS spool_step_timing
  USES_TERMINAL
  COMMENT "Per-step time of every instruction-count case, a million steps each (build/.../step_timing.json)")

find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(SPOOL_ICOUNT_BUDGET ${CMAKE_CURRENT_SOURCE_DIR}/icount_budget.tsv)
add_custom_target(icount
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/icount/icount.py run $<TARGET_FILE:spool_icount>
          --out ${CMAKE_CURRENT_BINARY_DIR}/icount_counts.tsv
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/icount/icount.py check
          ${CMAKE_CURRENT_BINARY_DIR}/icount_counts.tsv ${SPOOL_ICOUNT_BUDGET}
  DEPENDS spool_icount
  USES_TERMINAL
  COMMENT "Instruction counts per step against benchmarks/icount_budget.tsv")

option(SPOOL_ICOUNT_GATE "Register the instruction-count gate and its test with ctest (g++ only)" OFF)
if(SPOOL_ICOUNT_GATE AND SPOOL_BUILD_TESTS AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_test(NAME icount.gate
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/icount/gate_test.sh
            $<TARGET_FILE:Python3::Interpreter> ${CMAKE_CURRENT_SOURCE_DIR}/icount/icount.py
            $<TARGET_FILE:spool_icount> ${SPOOL_ICOUNT_BUDGET} ${CMAKE_CURRENT_BINARY_DIR}/gate_test)
  set_tests_properties(icount.gate PROPERTIES LABELS icount)
endif()
