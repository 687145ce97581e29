#include "files/digest.h"

#include <cinttypes>
#include <cstdio>

namespace atlas {

std::uint64_t Fnv1a64(std::string_view bytes, std::uint64_t hash) {
  // FNV-1a, 64 bit: offset basis (the default of `hash`) and prime of
  // Fowler, Noll and Vo.
  for (unsigned char byte : bytes) {
    hash ^= byte;
    hash *= 0x100000001b3ull;
  }
  return hash;
}

std::string Hex64(std::uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof text, "%016" PRIx64, value);
  return text;
}

}  // namespace atlas
