// Umbrella header: everything spool offers at run time and design time.
#pragma once

#include "spool/block.hpp"
#include "spool/expected.hpp"
#include "spool/units.hpp"

#include "spool/linalg/riccati.hpp"
#include "spool/linalg/zoh.hpp"

#include "spool/control/conditional_integrator.hpp"
#include "spool/control/imc.hpp"
#include "spool/control/kalman.hpp"
#include "spool/control/lowpass.hpp"
#include "spool/control/lqr.hpp"
#include "spool/control/pade.hpp"
#include "spool/control/pid.hpp"
#include "spool/control/speed_controller.hpp"
#include "spool/control/state_space.hpp"

#include "spool/maps/map_data.hpp"
#include "spool/maps/map_reader.hpp"
#include "spool/maps/table.hpp"

#include "spool/turbo/compressor.hpp"
#include "spool/turbo/corrected.hpp"
#include "spool/turbo/fit_compressor.hpp"
#include "spool/turbo/fit_turbine.hpp"
#include "spool/turbo/gas.hpp"
#include "spool/turbo/turbine.hpp"
#include "spool/turbo/wastegate.hpp"

#include "spool/setpoint/map_setpoint.hpp"
#include "spool/setpoint/physical_setpoint.hpp"
#include "spool/setpoint/setpoint_ports.hpp"
#include "spool/setpoint/zero_slope_setpoint.hpp"

#include "spool/servo/end_stop_search.hpp"
#include "spool/servo/wastegate_servo.hpp"

#include "spool/compensator/compensator.hpp"
#include "spool/compensator/empirical_compensator.hpp"
#include "spool/compensator/fit_empirical_compensator.hpp"
#include "spool/compensator/fit_physical_compensator.hpp"
#include "spool/compensator/physical_compensator.hpp"

#include "spool/detect/cusum.hpp"
#include "spool/ident/fit_metric.hpp"
#include "spool/ident/process_models.hpp"
#include "spool/ident/superposition.hpp"
#include "spool/spectral/spectrum.hpp"

#include "spool/plant/electric_actuator.hpp"
#include "spool/plant/exhaust_pulsation.hpp"
#include "spool/plant/sensor.hpp"
#include "spool/plant/vacuum_actuator.hpp"
#include "spool/plant/engine/drive_cycle.hpp"
#include "spool/plant/engine/engine_experiments.hpp"
#include "spool/plant/engine/engine_parameters.hpp"
#include "spool/plant/engine/engine_simulator.hpp"
#include "spool/plant/engine/mean_value_engine.hpp"
#include "spool/plant/engine/restrictions.hpp"
#include "spool/plant/engine/steady_state.hpp"
#include "spool/plant/engine/turbocharged_engine.hpp"
#include "spool/plant/engine/validation_bench.hpp"
// (spool/plant/engine/reference_engine.hpp, the reference integrator, brings in Boost.Odeint:
// include it where it is needed)
#include "spool/sim/closed_loop.hpp"
#include "spool/sim/rosenbrock.hpp"
#include "spool/sim/servo_loop.hpp"
#include "spool/sim/step_response.hpp"
#include "spool/sim/turbo_speed_loop.hpp"
