function(spool_example name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE spool::spool spool_compiled_design)
  spool_warnings(${name})
endfunction()

spool_example(actuator_pd)
spool_example(actuator_init)
spool_example(actuator_step)
spool_example(vacuum_vs_electric)
spool_example(fit_compressor_map)
spool_example(fit_turbine_map)
spool_example(engine_map)
spool_example(engine_turbo_models)
spool_example(engine_steps)
spool_example(engine_closed_loop)
spool_example(boost_step)
spool_example(fault_injection)
spool_example(monte_carlo)

# The examples run on the bundled data as tests: they must finish and print their JSON.
if(SPOOL_BUILD_TESTS)
  foreach(program fit_compressor_map fit_turbine_map)
    if(program STREQUAL fit_compressor_map)
      set(map ${PROJECT_SOURCE_DIR}/data/gt35v-compressor-map/compressor_map.csv)
    else()
      set(map ${PROJECT_SOURCE_DIR}/data/sample-turbine-map/turbine_map.csv)
    endif()
    add_test(NAME example.${program} COMMAND ${program} ${map} --json --out ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(example.${program} PROPERTIES PASS_REGULAR_EXPRESSION "\"mean_rel_error\"" LABELS example)
  endforeach()
  add_test(NAME example.actuator_init COMMAND actuator_init --out ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example.actuator_init PROPERTIES PASS_REGULAR_EXPRESSION "found after" LABELS example)
  add_test(NAME example.actuator_step COMMAND actuator_step --out ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example.actuator_step PROPERTIES PASS_REGULAR_EXPRESSION "bound" LABELS example)
  add_test(NAME example.vacuum_vs_electric COMMAND vacuum_vs_electric --out ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example.vacuum_vs_electric PROPERTIES PASS_REGULAR_EXPRESSION "closed->open" LABELS example)
  add_test(NAME example.engine_map COMMAND engine_map --out ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example.engine_map PROPERTIES PASS_REGULAR_EXPRESSION "40 steady states, 0 without one" LABELS example)
  add_test(NAME example.engine_turbo_models COMMAND engine_turbo_models --out ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example.engine_turbo_models PROPERTIES PASS_REGULAR_EXPRESSION "20 operating points, 0 without a steady state" LABELS example)
  add_test(NAME example.engine_steps COMMAND engine_steps --out ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example.engine_steps PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*engine_steps.csv" LABELS example)
  add_test(NAME example.engine_closed_loop COMMAND engine_closed_loop --seconds 6 --out ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example.engine_closed_loop PROPERTIES PASS_REGULAR_EXPRESSION "worst engine state" LABELS example)
  # its diagnostics: ideal sensors, and a second reference replaying the plant's own commands
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/replay)
  add_test(NAME example.engine_closed_loop_replay
           COMMAND engine_closed_loop --seconds 1 --replay --ideal-sensors --out ${CMAKE_CURRENT_BINARY_DIR}/replay)
  set_tests_properties(example.engine_closed_loop_replay PROPERTIES
                       PASS_REGULAR_EXPRESSION "ideal sensors.*driven by the plant's own commands.*worst engine state"
                       LABELS example)
  add_test(NAME example.boost_step COMMAND boost_step --json --out ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example.boost_step PROPERTIES PASS_REGULAR_EXPRESSION "\"physical_limit_t90_s\"" LABELS example)
  # in the sweep label: under the sanitizers its steady states take minutes
  add_test(NAME example.boost_step_held_range COMMAND boost_step --rpm 2000 --held-range)
  set_tests_properties(example.boost_step_held_range PROPERTIES
                       PASS_REGULAR_EXPRESSION " 1\\.40 +1[0-9][0-9]\\.[0-9] +1[0-9][0-9]\\.[0-9] +[0-9]+\\.[0-9] "
                       LABELS "example;sweep")
  # the compensator against the steady states at 3000 rpm; in the sweep label with the held range
  add_test(NAME example.boost_step_compensator_error COMMAND boost_step --rpm 3000 --load 1.59 --compensator-error)
  set(row "+0\\.00 +[0-9.]+ +0\\.[0-9]+ +[0-9]+ +[0-9]+ +[-+][0-9]+ +0\\.[0-9]+")
  set_tests_properties(example.boost_step_compensator_error PROPERTIES
                       PASS_REGULAR_EXPRESSION "wide open ${row}.* 1\\.59 ${row}" LABELS "example;sweep")
  # the physical compensator (4.28)-(4.32) in its place: its speed at the shut stop at 3000 rpm,
  # wide open and at 1.59 g/rev, within 400 rad/s of the engine's (the empirical one is 4386 and
  # 405 rad/s high there), and the step run with it
  add_test(NAME example.boost_step_compensator_error_physical
           COMMAND boost_step --rpm 3000 --load 1.59 --compensator-error --compensator physical)
  set(near "+0\\.00 +[0-9.]+ +0\\.[0-9]+ +[0-9]+ +[0-9]+ +[-+][0-3]?[0-9]?[0-9] +0\\.[0-9]+")
  set_tests_properties(example.boost_step_compensator_error_physical PROPERTIES
                       PASS_REGULAR_EXPRESSION "^physical compensator .*wide open ${near}.* 1\\.59 ${near}"
                       LABELS "example;sweep")
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/physical_compensator)
  add_test(NAME example.boost_step_physical_compensator
           COMMAND boost_step --compensator physical --json --out ${CMAKE_CURRENT_BINARY_DIR}/physical_compensator)
  set_tests_properties(example.boost_step_physical_compensator PROPERTIES
                       PASS_REGULAR_EXPRESSION "\"cascade physical \\+ imc \\(physical f_turb\\)\": {\"t90_s\": [0-9]"
                       LABELS "example;sweep")
  # the sweep (seven steps, four controllers each): not in the sanitizer preset, where it takes minutes
  add_test(NAME example.boost_sweep COMMAND boost_step --sweep --out ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example.boost_sweep PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*boost_sweep.csv" LABELS "example;sweep"
                       FIXTURES_SETUP boost_sweep_csv)
  # the sweep's table of docs/cascade/boost_controller.md, printed from the CSV it wrote
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME example.boost_sweep_table
             COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/sweep_table.py ${CMAKE_CURRENT_BINARY_DIR}/boost_sweep.csv)
    set_tests_properties(example.boost_sweep_table PROPERTIES FIXTURES_REQUIRED boost_sweep_csv LABELS "example;sweep"
                         PASS_REGULAR_EXPRESSION "\\| 3000 \\| 1\\.59 g/rev \\| 170 -> 210 \\| [0-9.]+ \\| physical \\+ IMC \\|")
  endif()
  # the goals checked on the sweep's rows and on one step run for it, to the verdicts of
  # docs/cascade/boost_controller.md: a change of the experiment's results fails here until the
  # docs say what it changed
  if(Python3_Interpreter_FOUND)
    set(goals ${PROJECT_SOURCE_DIR}/scripts/boost_goals.py)
    add_test(NAME example.boost_goals_sweep
             COMMAND Python3::Interpreter ${goals} --csv ${CMAKE_CURRENT_BINARY_DIR}/boost_sweep.csv)
    set_tests_properties(example.boost_goals_sweep PROPERTIES FIXTURES_REQUIRED boost_sweep_csv LABELS "example;sweep"
                         PASS_REGULAR_EXPRESSION
                         "physical \\+ imc: every goal met on 7 of 7.*map \\+ imc: every goal met on 4 of 7")
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/goals)
    add_test(NAME example.boost_goals_run
             COMMAND Python3::Interpreter ${goals} $<TARGET_FILE:boost_step> --steps 0:140:220
                     --out ${CMAKE_CURRENT_BINARY_DIR}/goals)
    set_tests_properties(example.boost_goals_run PROPERTIES LABELS "example;sweep"
                         PASS_REGULAR_EXPRESSION
                         "140 -> 220 kPa +cascade physical \\+ imc .* every goal met")
  endif()
  # the cascade without the rise phase, with the set point fitted to the map, F_boost at 600 ms
  # and the calibration's steady states at BoostCalibrationOptions' loads
  # (docs/cascade/boost_controller.md, "Without the rise phase"): the sweep and its verdicts
  if(Python3_Interpreter_FOUND)
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/no_rise_phase)
    add_test(NAME example.boost_sweep_no_rise_phase
             COMMAND boost_step --sweep --no-rise-phase --setpoint-data map --calibration-loads 0.9,1.1,1.3,1.5,1.7
                     --out ${CMAKE_CURRENT_BINARY_DIR}/no_rise_phase)
    set_tests_properties(example.boost_sweep_no_rise_phase PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*boost_sweep.csv"
                         LABELS "example;sweep" FIXTURES_SETUP boost_sweep_no_rise_csv)
    add_test(NAME example.boost_goals_no_rise_phase
             COMMAND Python3::Interpreter ${goals} --csv ${CMAKE_CURRENT_BINARY_DIR}/no_rise_phase/boost_sweep.csv)
    set_tests_properties(example.boost_goals_no_rise_phase PROPERTIES FIXTURES_REQUIRED boost_sweep_no_rise_csv
                         LABELS "example;sweep" PASS_REGULAR_EXPRESSION
                         "physical \\+ imc \\(no rise phase\\): every goal met on 2 of 7.*map \\+ imc \\(no rise phase\\): every goal met on 6 of 7")
  endif()
  # the physical set point fitted to the compressor map instead of the engine's steady states; in
  # the sweep label, which the sanitizer preset leaves out: example.boost_step runs the same code
  # there but for the fit's data
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/map_fit)
  add_test(NAME example.boost_step_map_fit COMMAND boost_step --setpoint-data map --out ${CMAKE_CURRENT_BINARY_DIR}/map_fit)
  set_tests_properties(example.boost_step_map_fit PROPERTIES
                       PASS_REGULAR_EXPRESSION "speed error mean [0-9.]+ % over the compressor map.*wrote .*boost_step.csv"
                       LABELS "example;sweep")
  # every fault experiment: in the sweep label, which the sanitizer preset leaves out
  add_test(NAME example.fault_injection COMMAND fault_injection --out ${CMAKE_CURRENT_BINARY_DIR})
  # (a pass expression overrides the exit code: it names both of the program's conditions)
  set_tests_properties(example.fault_injection PROPERTIES
                       PASS_REGULAR_EXPRESSION "no turbo overspeed, no overboost beyond the limit\nno false alarm before any injection"
                       LABELS "example;sweep")
  # the whole Monte Carlo study of docs/reliability.md: no instability, no false alarm
  add_test(NAME example.monte_carlo COMMAND monte_carlo --runs 200 --seed 1 --out ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(example.monte_carlo PROPERTIES PASS_REGULAR_EXPRESSION "no instability, no false alarm" LABELS "example;sweep")
  add_test(NAME example.actuator_pd COMMAND actuator_pd)
  set_tests_properties(example.actuator_pd PROPERTIES PASS_REGULAR_EXPRESSION "settle" LABELS example)
endif()
