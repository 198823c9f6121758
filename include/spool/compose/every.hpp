// A rate divider: a block run once per N steps of the task that calls it, its output held in
// between (zero-order hold, as an ECU's slower task leaves its outputs).
//
//   auto slow = spool::every<10>(speed_loop);   // at 10 ms inside a 1 ms task
//
// The block runs on the first step after construction or reset and then on every N-th; the
// inputs of the steps in between are not seen by it (decimation without a filter: filter
// first if the input carries content above the slow rate's Nyquist frequency). `ran()` tells
// whether the last step ran the block. The wrapped block's ports are forwarded, so a divided
// block cascades like the block itself.
//
// The held output is kept as its bytes. A block's output is a struct of Boost.Units
// quantities, and Boost.Units 1.74's quantity declares its own copy constructor, so such a
// struct is not trivially copyable; holding it as a member would make every composed
// controller lose that property (docs/architecture.md). Each quantity has its scalar's size,
// alignment and standard layout (static_asserts in units.hpp), so the bytes are the values.
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>

#include "spool/block.hpp"
#include "spool/compose/ports.hpp"

namespace spool {

template <std::uint32_t N, class B>
  requires(assert_block<B>())
class Every {
  static_assert(N >= 1, "spool::every<N>: N is the number of fast steps per slow step and must be at least 1.");
  static_assert(std::is_standard_layout_v<typename B::output> && std::is_trivially_destructible_v<typename B::output> &&
                    std::is_default_constructible_v<typename B::output>,
                "spool::every<N>: the block's output must be a plain struct of quantities and scalars (standard layout, "
                "trivially destructible, default constructible) for its value to be held between slow steps.");

 public:
  using scalar = typename B::scalar;
  using block_type = B;
  using input = typename B::input;
  using output = typename B::output;
  static constexpr std::uint32_t divider = N;

  Every() noexcept { hold(output{}); }
  explicit Every(const B& block) noexcept : block_(block) { hold(output{}); }

  [[nodiscard]] output step(const input& in) noexcept {
    return step_lazily([&in]() noexcept -> const input& { return in; });
  }

  /// step() with the input made by `make_input()` only on the steps that run the block: a
  /// caller that gathers the block's input from its own signals gathers it one step in N.
  template <class MakeInput>
    requires std::is_nothrow_invocable_v<MakeInput&>
  [[nodiscard]] output step_lazily(MakeInput&& make_input) noexcept {
    ran_ = phase_ == 0;
    phase_ = phase_ + 1 == N ? 0 : phase_ + 1;
    if (ran_) {
      const output y = block_.step(make_input());
      hold(y);
      return y;
    }
    return held();
  }

  void reset() noexcept {
    block_.reset();
    hold(output{});
    phase_ = 0;
    ran_ = false;
  }

  /// The output the last run of the block gave (a default output before the first).
  [[nodiscard]] output held() const noexcept {
    output y{};
    std::memcpy(static_cast<void*>(&y), held_, sizeof(output));
    return y;
  }

  static constexpr auto& reference_of(input& in) noexcept
    requires detail::names_reference_port<B>
  {
    return B::reference_of(in);
  }
  static constexpr const auto& command_of(const output& out) noexcept
    requires detail::names_command_port<B>
  {
    return B::command_of(out);
  }

  /// Whether the last step ran the block (and not only held its output).
  [[nodiscard]] constexpr bool ran() const noexcept { return ran_; }
  /// Fast steps until the block runs again: 0 when the next step runs it.
  [[nodiscard]] constexpr std::uint32_t steps_to_next() const noexcept { return phase_ == 0 ? 0 : N - phase_; }
  [[nodiscard]] constexpr B& block() noexcept { return block_; }
  [[nodiscard]] constexpr const B& block() const noexcept { return block_; }

 private:
  void hold(const output& y) noexcept { std::memcpy(held_, static_cast<const void*>(&y), sizeof(output)); }

  B block_{};
  alignas(output) unsigned char held_[sizeof(output)]{};
  std::uint32_t phase_ = 0;
  bool ran_ = false;
};

/// `block` run once per N calls of the task that steps the result.
template <std::uint32_t N, class B>
[[nodiscard]] Every<N, B> every(const B& block) noexcept {
  return Every<N, B>(block);
}

}  // namespace spool
