// Helpers between IDL sequences/strings (plain C structs) and C++ containers.
// Borrow() points a sequence at caller-owned memory for a write (no copy; the caller keeps the
// container alive until the write returns). View() reads a received sequence as a span.
#pragma once

#include <algorithm>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace apprentice::dds {

template <typename Seq, typename T>
void Borrow(Seq& seq, std::vector<T>& values) {
  seq._buffer = values.data();
  seq._length = static_cast<uint32_t>(values.size());
  seq._maximum = seq._length;
  seq._release = false;
}

template <typename Seq>
auto View(const Seq& seq) {
  using T = std::remove_pointer_t<decltype(seq._buffer)>;
  return std::span<const T>(seq._buffer, seq._buffer == nullptr ? 0 : seq._length);
}

// Copies text into a bounded IDL string (char[N]), truncating; always NUL-terminated.
template <size_t N>
void SetString(char (&field)[N], std::string_view text) {
  const size_t n = std::min(text.size(), N - 1);
  std::memcpy(field, text.data(), n);
  field[n] = '\0';
}

template <size_t N>
std::string_view GetString(const char (&field)[N]) {
  return std::string_view(field, strnlen(field, N));
}

}  // namespace apprentice::dds
