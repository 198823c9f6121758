// Instruction count of the mean value engine model's 1 ms step (plant simulation, double):
// the cost that sets how many closed-loop experiments run per second. In a translation unit
// of its own, apart from the run-time blocks' cases.
#include "icount.hpp"

#include "spool/plant/engine/engine_simulator.hpp"

#include <cmath>
#include <cstddef>
#include <vector>

namespace {
/// The mean value engine model advanced by one 1 ms ROS2 step per call (plant simulation,
/// double only): the cost that sets how many closed-loop experiments run per second.
struct EngineStep {
  using input = spool::plant::EngineInput;
  const spool::plant::MeanValueEngine& engine;
  spool::plant::EngineSimulator sim;
  spool::plant::EngineState start;
  explicit EngineStep(const spool::plant::MeanValueEngine& e) : engine(e), sim(e, 1e-3, 10), start(e.initial_state({}, 5000.0)) {
    reset();
  }
  void reset() noexcept { sim.set_state(start); }
  [[nodiscard]] double step(const input& u) noexcept {
    sim.advance(u, 1e-3);
    return sim.state()[spool::plant::w_tc];
  }
};

}  // namespace

void engine_cases() {
  const spool::plant::MeanValueEngine engine;
  EngineStep plant(engine);
  // a drive: 3000 rpm, the throttle between 20 % and wide open every 0.5 s, the wastegate moving
  std::vector<spool::plant::EngineInput> drive(2000);
  for (std::size_t k = 0; k < drive.size(); ++k) {
    drive[k].engine_speed = 3000.0 * 3.14159265358979 / 30.0;
    drive[k].throttle = (k / 500) % 2 ? 100.0 : 20.0;
    drive[k].wastegate = 0.3 + 0.2 * std::sin(static_cast<double>(k) * 1e-3 * 6.0);
  }
  spool::icount::count_steps("engine_simulator/double/drive_1ms", plant, drive);
}

