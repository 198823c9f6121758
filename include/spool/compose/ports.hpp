// The ports by which blocks are chained: a block that can be driven by another names its
// reference, a block that can drive another names its command.
//
//   struct SpeedLoop {
//     ...
//     static constexpr auto& reference_of(input& in) noexcept { return in.reference; }
//     static constexpr const auto& command_of(const output& out) noexcept { return out.position; }
//   };
//
// They are functions rather than member pointers so that a composite (a cascade of cascades)
// can forward them to the block inside it. `spool::cascade` asks for them and checks, one
// sentence per requirement, that the command fits the reference: the same scalar and the same
// quantity.
#pragma once

#include <type_traits>

namespace spool {

namespace detail {
template <class B> concept names_reference_port = requires(typename B::input& in) {
  { B::reference_of(in) };
  requires std::is_lvalue_reference_v<decltype(B::reference_of(in))>;
};
template <class B> concept names_command_port = requires(const typename B::output& out) {
  { B::command_of(out) };
};
}  // namespace detail

/// The type of the signal a block takes as its reference.
template <class B>
using reference_type = std::remove_cvref_t<decltype(B::reference_of(std::declval<typename B::input&>()))>;

/// The type of the signal a block gives as its command.
template <class B>
using command_type = std::remove_cvref_t<decltype(B::command_of(std::declval<const typename B::output&>()))>;

}  // namespace spool
