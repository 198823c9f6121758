// Instruction count of one millisecond of the closed-loop engine experiment: the turbo-speed
// PI and the wastegate servo at 1 kHz, the electric actuator, the mean value engine model and
// the sensors, over the 25 s drive cycle with wide-open throttle (plant simulation, double). In
// a translation unit of its own, apart from the run-time blocks' cases.
#include "icount.hpp"

#include "spool/plant/engine/steady_state.hpp"
#include "spool/plant/engine/turbocharged_engine.hpp"
#include "spool/sim/turbo_speed_loop.hpp"

#include <numbers>
#include <vector>

namespace {
struct ClosedLoopStep {
  using input = double;  // the time of the sample
  const spool::plant::MeanValueEngine& engine;
  const spool::plant::DriveCycle& cycle;
  spool::plant::EngineState start;
  spool::plant::TurbochargedEngine plant;
  spool::sim::TurboSpeedLoop design, loop;

  ClosedLoopStep(const spool::plant::MeanValueEngine& e, const spool::plant::DriveCycle& c, const spool::plant::EngineState& x0)
      : engine(e), cycle(c), start(x0), plant(e), design(spool::sim::TurboSpeedLoop::design(plant.options().actuator, c).value()),
        loop(design) {
    reset();
  }
  void reset() noexcept {
    plant.set_state(start, 1.0, {});
    loop = design;
  }
  [[nodiscard]] double step(double t) noexcept {
    plant.advance(loop(plant.measurements(), t), 1e-3);
    return plant.engine_state()[spool::plant::w_tc];
  }
};
}  // namespace

void closed_loop_cases() {
  const spool::plant::MeanValueEngine engine;
  const auto cycle = spool::plant::wot_drive_cycle();
  spool::plant::EngineInput u;
  u.engine_speed = 1500.0 * std::numbers::pi / 30.0;
  u.throttle = 20.0;
  const auto start = spool::plant::steady_state(engine, u).value().state;
  ClosedLoopStep step(engine, cycle, start);
  std::vector<double> times(static_cast<std::size_t>(cycle.duration() * 1e3));
  for (std::size_t k = 0; k < times.size(); ++k) times[k] = static_cast<double>(k) * 1e-3;
  spool::icount::count_steps("closed_loop/double/wot_cycle_1ms", step, times);
}
