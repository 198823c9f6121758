// Per-step timing of the instruction-count cases, for the worst case rather than the mean.
//
// `spool_step_timing` (icount_main.cpp built with SPOOL_STEP_TIMING) runs every case of the
// instruction-count harness, outside valgrind: each case's input sequence (the same path
// classes: tracking, both limits, anti-windup, set-point jumps, NaN and infinities, start-up
// search, fault) is stepped in passes, each from the block's reset state, until at least
// `--min-steps` steps (a million by default) have been timed one at a time. The cycle counter
// is read around each step (rdtsc between lfences on x86-64, so that the step's instructions
// stay between the two reads; steady_clock elsewhere) and the timer's own median cost is
// subtracted.
//
// Each step is run `--repetitions` times (5 by default) from the same state (a copy of the
// block taken before it) and its time is the lowest of them. A step slow in every repetition
// is slow because of the path it takes; one slow in a single repetition was interrupted, and
// on a shared machine some are: from 20 us to a few ms, a few hundred times a second. The
// median, the 99.99th percentile and the maximum of those per-step times are reported per
// case, and beside them the highest single time seen, interruptions included. Per block, each
// figure is the largest of its cases' (the hand-written and C references left out). Repeating a
// step warms its path in the branch predictors and caches: the figures are for a warm path.
// They are wall-clock figures of whatever machine runs them; the deterministic figures, which
// CI gates on, are the instruction counts.
#pragma once

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>
#if defined(__x86_64__)
#include <x86intrin.h>
#endif

namespace spool::icount::timing {

struct Options {
  std::size_t min_steps = 1'000'000;
  std::size_t repetitions = 5;
  std::string json_path;  ///< where the figures go as JSON; empty: nowhere
};
inline Options& options() noexcept {
  static Options o;
  return o;
}

inline bool positive_count(const char* option, const char* text, std::size_t& out, unsigned long long limit) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long n = text[0] >= '0' && text[0] <= '9' ? std::strtoull(text, &end, 10) : 0;
  if (end == nullptr || *end != '\0' || errno != 0 || n == 0 || n > limit) {
    std::fprintf(stderr, "spool_step_timing: %s needs a whole number from 1 to %llu, not '%s'\n", option, limit, text);
    return false;
  }
  out = static_cast<std::size_t>(n);
  return true;
}

/// Reads the options of `spool_step_timing [--min-steps N] [--repetitions R] [--out FILE]`;
/// false, with a message, on anything else.
inline bool parse_options(int argc, char** argv) {
  auto& o = options();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--min-steps" && i + 1 < argc) {
      if (!positive_count("--min-steps", argv[++i], o.min_steps, 100'000'000)) return false;
    } else if (a == "--repetitions" && i + 1 < argc) {
      if (!positive_count("--repetitions", argv[++i], o.repetitions, 1000)) return false;
    } else if (a == "--out" && i + 1 < argc) {
      o.json_path = argv[++i];
    } else {
      std::fprintf(stderr,
                   "usage: spool_step_timing [--min-steps N] [--repetitions R] [--out FILE.json]\n"
                   "  times every step of every case, N steps at least (1000000), each the lowest of R runs from\n"
                   "  the same state (5): their median, 99.99th percentile and maximum, and the highest single run\n"
                   "spool_step_timing: unexpected argument '%s'\n",
                   a.c_str());
      return false;
    }
  }
  return true;
}

/// The cycle counter (x86-64) or steady_clock's nanoseconds.
inline std::uint64_t ticks() noexcept {
#if defined(__x86_64__)
  _mm_lfence();
  const std::uint64_t t = __rdtsc();
  _mm_lfence();
  return t;
#else
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count());
#endif
}

struct Clock {
  double ns_per_tick;
  double overhead_ticks;  ///< the median of two back-to-back reads: what every timed step carries
};

inline std::uint32_t clamp_ticks(std::uint64_t t) noexcept {
  return static_cast<std::uint32_t>(std::min<std::uint64_t>(t, std::numeric_limits<std::uint32_t>::max()));
}

inline std::uint32_t nth(std::vector<std::uint32_t>& v, std::size_t k) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

inline Clock calibrate() {
  using steady = std::chrono::steady_clock;
  const auto w0 = steady::now();
  const auto t0 = ticks();
  while (steady::now() - w0 < std::chrono::milliseconds(200)) {
  }
  const auto t1 = ticks();
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(steady::now() - w0).count();
  std::vector<std::uint32_t> empty(1'000'000);
  for (auto& e : empty) {
    const auto a = ticks();
    const auto b = ticks();
    e = clamp_ticks(b - a);
  }
  return {static_cast<double>(ns) / static_cast<double>(t1 - t0), static_cast<double>(nth(empty, empty.size() / 2))};
}

inline const Clock& clock() {
  static const Clock c = calibrate();
  return c;
}

struct Figures {
  std::string name;
  std::size_t steps;
  double median_ns, p9999_ns, max_ns;  ///< of the per-step times, each the lowest of its repetitions
  double highest_ns;                   ///< the slowest single run of a step
};
inline std::vector<Figures>& results() {
  static std::vector<Figures> r;
  return r;
}

/// Median, 99.99th percentile and maximum of the per-step times, the highest single time,
/// in ns with the timer's cost subtracted.
inline void summarise(const std::string& name, std::vector<std::uint32_t>& t, std::uint32_t highest) {
  const auto& c = clock();
  const auto ns = [&](std::uint32_t x) { return std::max(0.0, (static_cast<double>(x) - c.overhead_ticks) * c.ns_per_tick); };
  const std::size_t n = t.size();
  const std::uint32_t max = *std::max_element(t.begin(), t.end());
  const std::uint32_t p9999 = nth(t, std::min(n - 1, (n * 9999 + 9999) / 10000 - 1));  // the ceil(0.9999 n)-th smallest
  const std::uint32_t median = nth(t, n / 2);
  results().push_back({name, n, ns(median), ns(p9999), ns(max), ns(highest)});
  std::printf("%-56s %9zu %9.1f %9.1f %10.1f %11.1f\n", name.c_str(), n, ns(median), ns(p9999), ns(max), ns(highest));
  std::fflush(stdout);
}

/// `block` back to the state `before`. A block without copy assignment (one holding a lambda,
/// or a reference to its model) is made again in place from the copy; should that copy throw,
/// the program ends rather than leave the caller a destroyed block.
template <class B>
void restore(B& block, const B& before) {
  if constexpr (std::is_copy_assignable_v<B>) {
    block = before;
  } else {
    std::destroy_at(&block);
    try {
      std::construct_at(&block, before);
    } catch (...) {
      std::fputs("spool_step_timing: a block could not be copied\n", stderr);
      std::abort();
    }
  }
}

/// Times `block.step` on the inputs (or on those with `selected[k]`), pass after pass from
/// the block's reset state, until at least options().min_steps steps are timed; each step
/// options().repetitions times from the state before it, keeping the lowest. A pass before
/// them warms caches and predictors. Never inlined, like the callgrind loops.
template <class B, class Keep>
[[gnu::noinline]] void time_steps(const std::string& name, B& block, const std::vector<typename B::input>& inputs,
                                  const std::vector<bool>* selected, Keep keep) {
  std::size_t per_pass = 0;
  for (std::size_t k = 0; k < inputs.size(); ++k) per_pass += (selected == nullptr || (*selected)[k]) ? 1 : 0;
  if (per_pass == 0) return;
  const std::size_t passes = (options().min_steps + per_pass - 1) / per_pass;
  std::vector<std::uint32_t> t;
  t.reserve(passes * per_pass);
  std::uint32_t highest = 0;
  block.reset();
  for (const auto& in : inputs) keep(block.step(in));
  for (std::size_t p = 0; p < passes; ++p) {
    block.reset();
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      if (selected != nullptr && !(*selected)[k]) {
        keep(block.step(inputs[k]));
        continue;
      }
      const B before = block;
      std::uint32_t best = std::numeric_limits<std::uint32_t>::max();
      for (std::size_t r = 0; r < options().repetitions; ++r) {
        if (r > 0) restore(block, before);
        const std::uint64_t t0 = ticks();
        keep(block.step(inputs[k]));
        const std::uint64_t t1 = ticks();
        const std::uint32_t dt = clamp_ticks(t1 - t0);
        best = std::min(best, dt);
        highest = std::max(highest, dt);
      }
      t.push_back(best);
    }
  }
  block.reset();
  summarise(name, t, highest);
}

inline void print_header() {
  const auto& c = clock();
  std::printf("per-step time in ns, the timer's own %.0f ticks (%.1f ns) subtracted, %.4f ns per tick: each step the\n"
              "lowest of %zu runs from the same state; their median, 99.99th percentile and maximum, and the\n"
              "highest single run (interruptions included)\n",
              c.overhead_ticks, c.overhead_ticks * c.ns_per_tick, c.ns_per_tick, options().repetitions);
  std::printf("%-56s %9s %9s %9s %10s %11s\n", "case", "steps", "median", "p99.99", "max", "highest");
}

/// The block a case belongs to: its name up to the scalar type, with the scalar.
inline std::string block_of(const std::string& case_name) {
  const auto first = case_name.find('/');
  if (first == std::string::npos) return case_name;
  const auto second = case_name.find('/', first + 1);
  return second == std::string::npos ? case_name : case_name.substr(0, second);
}

/// Per block, the worst over its path classes; then the JSON file, if one was asked for.
inline bool finish() {
  std::map<std::string, Figures> worst;
  for (const auto& r : results()) {
    if (r.name.find("/hand-") != std::string::npos || r.name.find("/c-reference") != std::string::npos)
      continue;  // the references, not the library's blocks
    auto [it, fresh] = worst.try_emplace(block_of(r.name), Figures{block_of(r.name), 0, 0.0, 0.0, 0.0, 0.0});
    auto& w = it->second;
    w.steps += r.steps;
    w.median_ns = std::max(w.median_ns, r.median_ns);
    w.p9999_ns = std::max(w.p9999_ns, r.p9999_ns);
    w.max_ns = std::max(w.max_ns, r.max_ns);
    w.highest_ns = std::max(w.highest_ns, r.highest_ns);
  }
  std::printf("\nper block, the worst of its path classes\n%-56s %9s %9s %9s %10s %11s\n", "block", "steps", "median",
              "p99.99", "max", "highest");
  for (const auto& [name, w] : worst)
    std::printf("%-56s %9zu %9.1f %9.1f %10.1f %11.1f\n", name.c_str(), w.steps, w.median_ns, w.p9999_ns, w.max_ns,
                w.highest_ns);
  if (options().json_path.empty()) return true;
  std::FILE* f = std::fopen(options().json_path.c_str(), "w");
  if (f == nullptr) {
    std::fprintf(stderr, "spool_step_timing: cannot write %s: %s\n", options().json_path.c_str(), std::strerror(errno));
    return false;
  }
  const auto& c = clock();
  std::fprintf(f,
               "{\n  \"ns_per_tick\": %.6f,\n  \"timer_overhead_ticks\": %.1f,\n  \"min_steps\": %zu,\n"
               "  \"repetitions\": %zu,\n  \"cases\": [\n",
               c.ns_per_tick, c.overhead_ticks, options().min_steps, options().repetitions);
  for (std::size_t i = 0; i < results().size(); ++i) {
    const auto& r = results()[i];
    if (r.name.find_first_of("\"\\") != std::string::npos) {  // the names are the harness's own: never
      std::fprintf(stderr, "spool_step_timing: a case name with a quote or backslash: %s\n", r.name.c_str());
      std::fclose(f);
      return false;
    }
    std::fprintf(f,
                 "    {\"name\": \"%s\", \"steps\": %zu, \"median_ns\": %.1f, \"p99.99_ns\": %.1f, \"max_ns\": %.1f, "
                 "\"highest_ns\": %.1f}%s\n",
                 r.name.c_str(), r.steps, r.median_ns, r.p9999_ns, r.max_ns, r.highest_ns, i + 1 < results().size() ? "," : "");
  }
  std::fprintf(f, "  ]\n}\n");
  return std::fclose(f) == 0;
}

}  // namespace spool::icount::timing
