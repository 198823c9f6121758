// Two blocks in cascade: the outer block's command is the inner block's reference.
//
//   auto c = spool::cascade(outer, inner);      // Cascade<Outer, Inner>, a plain value
//   auto y = c.step({outer_input, inner_input}); // inner_input's reference is overwritten
//
// Each step runs the outer block, then the inner block with the outer command as its reference;
// the output holds both outputs. The blocks run at the same rate: wrap a block in
// `spool::every<N>` (every.hpp) to run it once per N steps. A cascade is itself a block, with
// the outer block's reference and the inner block's command as its own ports, so cascades nest.
//
// Compile-time checks, each a sentence: both are blocks, both use one scalar type, the outer
// block names a command port and the inner a reference port (ports.hpp), and the command is the
// same quantity as the reference (a unit mismatch does not compile).
#pragma once

#include <type_traits>

#include "spool/block.hpp"
#include "spool/compose/ports.hpp"

namespace spool {

namespace detail {
template <class Outer, class Inner>
consteval bool check_cascade() {
  static_assert(Block<Outer>, "spool::cascade: the outer block is not a spool block (see spool::assert_block for what it lacks).");
  static_assert(Block<Inner>, "spool::cascade: the inner block is not a spool block (see spool::assert_block for what it lacks).");
  if constexpr (Block<Outer> && Block<Inner>) {
    static_assert(std::is_same_v<typename Outer::scalar, typename Inner::scalar>,
                  "spool::cascade: the outer and the inner block use different scalar types (float and double): "
                  "compose blocks of one scalar type.");
    static_assert(names_command_port<Outer>,
                  "spool::cascade: the outer block names no command port: it needs "
                  "`static constexpr const auto& command_of(const output&) noexcept`, the signal that drives the inner block.");
    static_assert(names_reference_port<Inner>,
                  "spool::cascade: the inner block names no reference port: it needs "
                  "`static constexpr auto& reference_of(input&) noexcept`, the signal the outer block drives.");
    if constexpr (std::is_same_v<typename Outer::scalar, typename Inner::scalar> && names_command_port<Outer> &&
                  names_reference_port<Inner>) {
      static_assert(std::is_same_v<command_type<Outer>, reference_type<Inner>>,
                    "spool::cascade: the outer block's command and the inner block's reference are different quantities "
                    "(a unit mismatch): the outer command must be exactly what the inner block takes as its reference.");
    }
  }
  return true;
}
}  // namespace detail

template <class Outer, class Inner>
  requires(detail::check_cascade<Outer, Inner>())
class Cascade {
 public:
  using scalar = typename Outer::scalar;
  using outer_type = Outer;
  using inner_type = Inner;
  struct input {
    typename Outer::input outer;
    typename Inner::input inner;  ///< its reference is taken from the outer block's command
  };
  struct output {
    typename Outer::output outer;
    typename Inner::output inner;
  };

  constexpr Cascade() noexcept = default;
  constexpr Cascade(const Outer& outer, const Inner& inner) noexcept : outer_(outer), inner_(inner) {}

  [[nodiscard]] constexpr output step(const input& in) noexcept {
    const typename Outer::output o = outer_.step(in.outer);
    typename Inner::input i = in.inner;
    Inner::reference_of(i) = Outer::command_of(o);
    return {o, inner_.step(i)};
  }

  constexpr void reset() noexcept {
    outer_.reset();
    inner_.reset();
  }

  static constexpr auto& reference_of(input& in) noexcept { return Outer::reference_of(in.outer); }
  static constexpr const auto& command_of(const output& out) noexcept { return Inner::command_of(out.inner); }

  [[nodiscard]] constexpr Outer& outer() noexcept { return outer_; }
  [[nodiscard]] constexpr const Outer& outer() const noexcept { return outer_; }
  [[nodiscard]] constexpr Inner& inner() noexcept { return inner_; }
  [[nodiscard]] constexpr const Inner& inner() const noexcept { return inner_; }

 private:
  Outer outer_{};
  Inner inner_{};
};

/// The cascade of `outer` driving `inner`.
template <class Outer, class Inner>
[[nodiscard]] constexpr Cascade<Outer, Inner> cascade(const Outer& outer, const Inner& inner) noexcept {
  return Cascade<Outer, Inner>(outer, inner);
}

}  // namespace spool
