// The project's one checksum: FNV-1a 64 (Fowler, Noll and Vo), over the
// bytes of tiles, configs, the result schema and the files a render lists.
// It guards against torn and mixed-up files, not against an adversary.
//
//   const std::uint64_t hash = atlas::Fnv1a64("atlas");
//   const std::string text = atlas::Hex64(hash);  // 16 lower-case hex digits
#ifndef ATLAS_FILES_DIGEST_H_
#define ATLAS_FILES_DIGEST_H_

#include <cstdint>
#include <string>
#include <string_view>

namespace atlas {

// FNV-1a 64 of `bytes`, continuing from `hash` (the offset basis: a fresh hash).
std::uint64_t Fnv1a64(std::string_view bytes, std::uint64_t hash = 0xcbf29ce484222325ull);

// `value` as 16 hexadecimal digits, zero-padded.
std::string Hex64(std::uint64_t value);

}  // namespace atlas

#endif  // ATLAS_FILES_DIGEST_H_
