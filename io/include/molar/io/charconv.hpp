#pragma once
/// \file charconv.hpp
/// std::from_chars for doubles on every standard library molar is built with (the readers in io/ and
/// the surface readers in tooth/ share it).
#include <locale.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>
#include <string_view>
#include <system_error>

namespace molar::io {

/// std::from_chars for a double. libc++ before 17 has none: there strtod in the C locale, which is
/// also correctly rounded (both standard libraries read the same doubles — the toolchain
/// reproducibility check depends on it), with from_chars' conventions: no leading blanks, no
/// hexadecimal, and out of range only for overflow or underflow to zero (glibc also reports ERANGE
/// for subnormal results).
inline std::from_chars_result double_from_chars(const char* first, const char* last, double& out) noexcept {
#if defined(_LIBCPP_VERSION) && _LIBCPP_VERSION < 170000
  const std::string_view s(first, static_cast<std::size_t>(last - first));
  if (s.empty() || s.front() == ' ' || s.front() == '\t' || s.front() == '\r' || s.front() == '\v' ||
      s.front() == '\f' || s.front() == '+' || (s.size() > 1 && (s[1] == 'x' || s[1] == 'X')) ||
      (s.size() > 2 && s.front() == '-' && (s[2] == 'x' || s[2] == 'X')))
    return {first, std::errc::invalid_argument};
  static const locale_t c_locale = newlocale(LC_ALL_MASK, "C", locale_t(0));
  const std::string copy(s);
  char* stop = nullptr;
  errno = 0;
  const double v = strtod_l(copy.c_str(), &stop, c_locale);
  const char* end = first + (stop - copy.c_str());
  if (stop == copy.c_str()) return {first, std::errc::invalid_argument};
  if (errno == ERANGE && (v == 0 || std::isinf(v))) return {end, std::errc::result_out_of_range};
  out = v;
  return {end, std::errc()};
#else
  return std::from_chars(first, last, out);
#endif
}

}  // namespace molar::io
