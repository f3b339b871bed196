// Private helpers of the campaign sources: hashing and seeding.
#pragma once

#include <cstdint>
#include <string>

namespace gripsim::campaign {

// splitmix64 (Steele, Lea, Flood 2014): a fast, well-mixed 64-bit bijection.
inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

inline std::uint64_t fnv1a64(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char ch : s) h = (h ^ ch) * 0x100000001b3ULL;
  return h;
}

}  // namespace gripsim::campaign
