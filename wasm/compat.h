#pragma once
// Force-included into the WebAssembly build only. Debian's Emscripten 3.1.6
// ships a libc++ without std::bit_cast (C++20, <bit>), which the model's
// sources use; give it the standard definition (a memcpy of the object
// representation, as the standard specifies, via the builtin the compiler
// has) when it is missing.
#include <bit>
#include <type_traits>

#if !defined(__cpp_lib_bit_cast)
namespace std {
// clang-format 14 misplaces a requires clause:
// clang-format off
template <class To, class From>
  requires(sizeof(To) == sizeof(From) && is_trivially_copyable_v<To> &&
           is_trivially_copyable_v<From>)
constexpr To bit_cast(const From& from) noexcept {
  return __builtin_bit_cast(To, from);
}
// clang-format on
}  // namespace std
#endif
