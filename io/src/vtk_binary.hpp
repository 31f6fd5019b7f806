#pragma once
/// \file vtk_binary.hpp
/// Internal to read_vtu.cpp: VTK's scalar types, binary values in either byte order, and the
/// base64 decoder for VTK's separately padded blocks ("VTK File Formats", binary and appended data).
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "scan.hpp"

namespace molar::io::detail {

/// A VTK scalar type: its size in bytes and whether it is a float or a (un)signed integer.
struct VtkType {
  std::size_t size = 0;
  enum Kind { signed_int, unsigned_int, real } kind = real;
};

inline std::optional<VtkType> vtk_type(std::string_view t) {
  if (t == "Int8") return VtkType{1, VtkType::signed_int};
  if (t == "UInt8") return VtkType{1, VtkType::unsigned_int};
  if (t == "Int16") return VtkType{2, VtkType::signed_int};
  if (t == "UInt16") return VtkType{2, VtkType::unsigned_int};
  if (t == "Int32") return VtkType{4, VtkType::signed_int};
  if (t == "UInt32") return VtkType{4, VtkType::unsigned_int};
  if (t == "Int64") return VtkType{8, VtkType::signed_int};
  if (t == "UInt64") return VtkType{8, VtkType::unsigned_int};
  if (t == "Float32") return VtkType{4, VtkType::real};
  if (t == "Float64") return VtkType{8, VtkType::real};
  return std::nullopt;
}

/// Copies `size` bytes at `p` into native order.
inline void native_bytes(const unsigned char* p, std::size_t size, bool big_endian, unsigned char* out) {
  std::memcpy(out, p, size);
  if (big_endian != (std::endian::native == std::endian::big)) std::reverse(out, out + size);
}

inline std::uint64_t unsigned_word(const unsigned char* p, std::size_t size, bool big_endian) {
  unsigned char b[8] = {};
  native_bytes(p, size, big_endian, b);
  if (size == 4) {
    std::uint32_t u;
    std::memcpy(&u, b, 4);
    return u;
  }
  std::uint64_t u;
  std::memcpy(&u, b, 8);
  return u;
}

/// One binary value, as a double (for coordinates) and, for integer types, exactly as an integer.
struct Value {
  double real = 0;
  std::int64_t integer = 0;
  bool is_integer = false;
  bool fits = true;  ///< false for a UInt64 above INT64_MAX
};

inline Value binary_value(const unsigned char* p, const VtkType& t, bool big_endian) {
  unsigned char b[8] = {};
  native_bytes(p, t.size, big_endian, b);
  Value v;
  if (t.kind == VtkType::real) {
    if (t.size == 4) {
      float f;
      std::memcpy(&f, b, 4);
      v.real = f;
    } else {
      std::memcpy(&v.real, b, 8);
    }
    return v;
  }
  v.is_integer = true;
  if (t.kind == VtkType::unsigned_int) {
    std::uint64_t u = 0;
    switch (t.size) {
      case 1:
        u = b[0];
        break;
      case 2: {
        std::uint16_t x;
        std::memcpy(&x, b, 2);
        u = x;
        break;
      }
      case 4: {
        std::uint32_t x;
        std::memcpy(&x, b, 4);
        u = x;
        break;
      }
      default:
        std::memcpy(&u, b, 8);
    }
    v.fits = u <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
    v.integer = static_cast<std::int64_t>(u);
  } else {
    switch (t.size) {
      case 1:
        v.integer = static_cast<std::int8_t>(b[0]);
        break;
      case 2: {
        std::int16_t x;
        std::memcpy(&x, b, 2);
        v.integer = x;
        break;
      }
      case 4: {
        std::int32_t x;
        std::memcpy(&x, b, 4);
        v.integer = x;
        break;
      }
      default:
        std::memcpy(&v.integer, b, 8);
    }
  }
  v.real = static_cast<double>(v.integer);
  return v;
}

/// The value of each base64 digit, -1 for any other byte (a table: the decoder's inner loop).
inline constexpr std::array<signed char, 256> base64_values = [] {
  std::array<signed char, 256> t{};
  t.fill(-1);
  for (int c = 0; c < 26; ++c) {
    t[static_cast<std::size_t>('A' + c)] = static_cast<signed char>(c);
    t[static_cast<std::size_t>('a' + c)] = static_cast<signed char>(26 + c);
  }
  for (int c = 0; c < 10; ++c) t[static_cast<std::size_t>('0' + c)] = static_cast<signed char>(52 + c);
  t[static_cast<std::size_t>('+')] = 62;
  t[static_cast<std::size_t>('/')] = 63;
  return t;
}();

inline int base64_digit(char c) { return base64_values[static_cast<unsigned char>(c)]; }

/// Decodes base64 (RFC 4648) skipping whitespace. VTK writes the header and the data as separately
/// padded base64 blocks, so padding ends a quantum and decoding goes on after it. Returns the
/// number of characters of `text` consumed when `max_bytes` bytes were produced (or all of it);
/// nullopt and the offending character's offset on a character outside the alphabet.
struct Base64Result {
  std::size_t consumed = 0;
  std::optional<std::size_t> bad_at;
};
inline Base64Result base64_decode(std::string_view text, std::string& out,
                                  std::size_t max_bytes = std::numeric_limits<std::size_t>::max()) {
  Base64Result r;
  out.reserve(out.size() + std::min(max_bytes, text.size() / 4 * 3 + 3));
  std::uint32_t acc = 0;
  int have = 0, pad = 0;
  std::size_t produced = 0;
  std::size_t i = 0;
  const auto* p = reinterpret_cast<const unsigned char*>(text.data());
  for (; i < text.size() && produced < max_bytes; ++i) {
    // Four digits in a row (almost all of the data): one quantum at once.
    if (have == 0 && i + 4 <= text.size()) {
      const int a = base64_values[p[i]], b = base64_values[p[i + 1]], c = base64_values[p[i + 2]],
                d = base64_values[p[i + 3]];
      if ((a | b | c | d) >= 0) {
        const auto v = static_cast<std::uint32_t>(a << 18 | b << 12 | c << 6 | d);
        const char bytes[3] = {static_cast<char>(v >> 16), static_cast<char>((v >> 8) & 0xFF),
                               static_cast<char>(v & 0xFF)};
        out.append(bytes, 3);
        produced += 3;
        i += 3;
        continue;
      }
    }
    char c = text[i];
    if (is_blank(c) || c == '\n') continue;
    if (c == '=') {
      ++pad;
    } else {
      int d = base64_digit(c);
      if (d < 0 || pad > 0) {
        r.bad_at = i;
        return r;
      }
      acc = (acc << 6) | static_cast<std::uint32_t>(d);
    }
    if (++have == 4) {
      if (pad > 2) {
        r.bad_at = i;
        return r;
      }
      acc <<= 6 * pad;
      const int bytes = 3 - pad;
      for (int k = 0; k < bytes; ++k) out.push_back(static_cast<char>((acc >> (16 - 8 * k)) & 0xFF));
      produced += static_cast<std::size_t>(bytes);
      acc = 0;
      have = pad = 0;
    }
  }
  if (have != 0 && i >= text.size()) {
    // A last quantum without its padding: decode the complete bytes it holds.
    if (have == 1) {
      r.bad_at = text.size() - 1;
      return r;
    }
    acc <<= 6 * (4 - have);
    for (int k = 0; k < have - 1; ++k) out.push_back(static_cast<char>((acc >> (16 - 8 * k)) & 0xFF));
  }
  r.consumed = i;
  return r;
}

}  // namespace molar::io::detail
