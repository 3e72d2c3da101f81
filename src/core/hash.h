// FNV-1a, 64 bits: the content hash of bundle files, of a dataset's stored config and of a resolved
// config's fingerprint. Not cryptographic; it tells damaged or changed bytes apart.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace cdas {

constexpr std::uint64_t kFnv1aOffsetBasis = 14695981039346656037ULL;

// `basis` other than FNV-1a's own is for hashes that were first stored with another one.
inline std::uint64_t fnv1a64(const char* data, std::size_t n, std::uint64_t basis = kFnv1aOffsetBasis) {
  std::uint64_t h = basis;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ULL;
  }
  return h;
}

// The hash as 16 hex digits.
inline std::string fnv1a64_hex(const std::string& s, std::uint64_t basis = kFnv1aOffsetBasis) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a64(s.data(), s.size(), basis)));
  return buf;
}

}  // namespace cdas
