#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace digihead::binary_io {

// Little helpers for the appearance model's binary payload: values are
// stored in the machine's byte order, which docs/formats.md fixes as
// little-endian (every platform we build on). Readers throw
// std::runtime_error("truncated at byte N") so callers can name the file.

template <typename T>
void put(std::string& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  const char* p = reinterpret_cast<const char*>(&v);
  out.append(p, sizeof(T));
}

template <typename T>
T get(const std::string& data, std::size_t& pos) {
  static_assert(std::is_trivially_copyable_v<T>);
  if (data.size() < pos || data.size() - pos < sizeof(T))
    throw std::runtime_error("truncated at byte " + std::to_string(data.size()));
  T v;
  std::memcpy(&v, data.data() + pos, sizeof(T));
  pos += sizeof(T);
  return v;
}

}  // namespace digihead::binary_io
