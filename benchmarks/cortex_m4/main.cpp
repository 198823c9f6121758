// The Cortex-M4F image for qemu-system-arm -M mps2-an386 (-icount shift=0 -semihosting): it
// designs the controller at start-up (the design code runs on the target too, in float and
// soft double), then steps it through the path classes of benchmarks/boost_controller_inputs.hpp
// and prints, per class, the instructions per step on every step, on the steps that run the
// slow loops, and on the costliest step.
//
// Instructions are counted with SysTick: under -icount shift=0 qemu's virtual clock advances
// 1 ns per executed instruction while SysTick counts the board's 25 MHz clock, so one tick is
// a fixed number of instructions. That number is measured first, on a loop of known length,
// and every figure is converted with it (a tick is about 40 instructions: a single step's
// count is known to +-1 tick, a mean over thousands of steps to a fraction of an instruction).
#include <cstdint>
#include <cstdio>
#include <type_traits>

#include "boost_controller_inputs.hpp"
#include "controller_step.hpp"

static_assert(std::is_same_v<spool::m4::Controller, spool::bench::BenchBoostController<float>>,
              "the image must count the controller the x86-64 figures count");

extern "C" {
extern std::uint32_t __bss_start__[], __bss_end__[], __stack_top[];
extern void (*__preinit_array_start[])(), (*__preinit_array_end[])(), (*__init_array_start[])(), (*__init_array_end[])();
[[noreturn]] void reset_handler();
[[noreturn]] void fault_handler();
}

namespace {

// ---- semihosting (ARM's debug interface; qemu's -semihosting) ---------------------------

int semihost(int operation, const void* argument) {
  register int r0 asm("r0") = operation;
  register const void* r1 asm("r1") = argument;
  asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}
void print(const char* s) { semihost(0x04, s); }  // SYS_WRITE0
[[noreturn]] void exit_with(bool success) {
  // SYS_EXIT: ADP_Stopped_ApplicationExit ends qemu with status 0, RunTimeErrorUnknown with 1
  semihost(0x18, reinterpret_cast<const void*>(success ? 0x20026u : 0x20023u));
  for (;;) {
  }
}

// ---- SysTick, counting down from 2^24 - 1 on the processor clock -------------------------

volatile std::uint32_t& reg(std::uintptr_t address) { return *reinterpret_cast<volatile std::uint32_t*>(address); }
void start_systick() {
  reg(0xE000E014) = 0xFFFFFF;  // SYST_RVR
  reg(0xE000E018) = 0;         // SYST_CVR
  reg(0xE000E010) = 5;         // SYST_CSR: processor clock, enabled, no interrupt
}
[[gnu::always_inline]] inline std::uint32_t systick() { return reg(0xE000E018); }
std::uint32_t ticks_between(std::uint32_t before, std::uint32_t after) { return (before - after) & 0xFFFFFFu; }

/// Instructions per SysTick tick, from a loop of 2 instructions per turn (subs, bne).
double instructions_per_tick() {
  std::uint32_t n = 2000000;
  const std::uint32_t t0 = systick();
  asm volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc", "memory");
  const std::uint32_t t1 = systick();
  return 4000000.0 / static_cast<double>(ticks_between(t0, t1));
}

struct Counts {
  std::uint64_t every = 0, slow = 0;
  std::uint32_t steps = 0, slow_steps = 0, worst = 0;
  std::uint32_t out_of_range = 0;  ///< duties not finite or outside [0, 1]
};

Counts count(const spool::m4::Controller& start, const std::vector<spool::EcuSignals<float>>& inputs) {
  spool_controller = start;
  Counts c;
  spool::m4::Controller::output out{};
  for (const auto& in : inputs) {
    const std::uint32_t t0 = systick();
    spool_controller_step(&in, &out);
    const std::uint32_t ticks = ticks_between(t0, systick());
    if (!(out.duty >= 0.0f && out.duty <= 1.0f)) ++c.out_of_range;
    c.every += ticks;
    ++c.steps;
    if (ticks > c.worst) c.worst = ticks;
    if (spool_controller.slow_loops_ran()) {
      c.slow += ticks;
      ++c.slow_steps;
    }
  }
  return c;
}

/// "name every_step=x slow_step=y worst_step=z" in instructions, one decimal.
void report(const char* name, const Counts& c, double per_tick) {
  auto tenths = [&](double ticks) { return static_cast<unsigned long>(ticks * per_tick * 10.0 + 0.5); };
  const unsigned long e = tenths(static_cast<double>(c.every) / c.steps),
                      s = c.slow_steps > 0 ? tenths(static_cast<double>(c.slow) / c.slow_steps) : 0, w = tenths(c.worst);
  char line[200];
  std::snprintf(line, sizeof line, "m4 boost_controller/float/%s steps=%lu every_step=%lu.%lu slow_step=%lu.%lu worst_step=%lu\n", name,
                static_cast<unsigned long>(c.steps), e / 10, e % 10, s / 10, s % 10, (w + 5) / 10);
  print(line);
  if (c.out_of_range > 0) {
    std::snprintf(line, sizeof line, "m4: %lu duties not finite or outside [0, 1]\n", static_cast<unsigned long>(c.out_of_range));
    print(line);
  }
}

/// The measurement; true when every duty was finite and within [0, 1]. Never inlined into
/// reset_handler, whose prologue must not touch the FPU before it is enabled.
[[gnu::noinline]] bool measure() {
  start_systick();
  const double per_tick = instructions_per_tick();
  char line[120];
  std::snprintf(line, sizeof line, "m4 instructions_per_tick=%lu.%03lu\n", static_cast<unsigned long>(per_tick),
                static_cast<unsigned long>((per_tick - static_cast<double>(static_cast<unsigned long>(per_tick))) * 1000.0));
  print(line);

  const auto running = spool::bench::make_boost_controller<float>();
  std::uint32_t bad = 0;
  auto run = [&](const char* name, const spool::m4::Controller& start, const std::vector<spool::EcuSignals<float>>& inputs) {
    const Counts c = count(start, inputs);
    report(name, c, per_tick);
    bad += c.out_of_range;
  };
  run("closed_loop", running, spool::bench::closed_loop_inputs<float>(running));
  run("saturated", running, spool::bench::saturated_inputs<float>());
  run("nonfinite", running, spool::bench::nonfinite_inputs<float>());
  run("searching", spool::bench::searching_controller(running), spool::bench::search_inputs<float>());
  run("fault", spool::bench::fault_start(running).controller, spool::bench::fault_inputs<float>());
  return bad == 0;
}

}  // namespace

// ---- start-up: no ROM-to-RAM copy (qemu loads .data in place), .bss zeroed, FPU on ------

extern "C" [[noreturn]] void reset_handler() {
  reg(0xE000ED88) |= 0xFu << 20;  // CPACR: CP10 and CP11 full access, before any FPU instruction
  asm volatile("dsb\n\tisb" ::: "memory");
  for (std::uint32_t* p = __bss_start__; p < __bss_end__; ++p) *p = 0;
  for (auto f = __preinit_array_start; f < __preinit_array_end; ++f) (*f)();
  for (auto f = __init_array_start; f < __init_array_end; ++f) (*f)();
  exit_with(measure());
}

// newlib's abort() and exit() end here (e.g. a design that fails: Expected::value() aborts)
extern "C" [[noreturn]] void _exit(int status) { exit_with(status == 0); }

extern "C" [[noreturn]] void fault_handler() {
  print("m4: fault\n");
  exit_with(false);
}

namespace {
struct VectorTable {
  const void* initial_stack;
  void (*handlers[15])();
};
}  // namespace

[[gnu::section(".vectors"), gnu::used]] const VectorTable vector_table = {
    __stack_top,
    {reset_handler, fault_handler, fault_handler, fault_handler, fault_handler, fault_handler, nullptr, nullptr, nullptr,
     nullptr, fault_handler, fault_handler, nullptr, fault_handler, fault_handler}};
