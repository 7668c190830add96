// reactdem DEM: the key of an unordered particle pair by stable ids (lower id first).
#pragma once
#include <cstdint>

namespace rd::dem {

inline std::uint64_t pair_key(std::int64_t a, std::int64_t b) {
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
}

}  // namespace rd::dem
