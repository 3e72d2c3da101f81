// The integrity check of a zip archive held in memory: every entry's CRC-32, as the archive's
// central directory records it, against the bytes it holds. LibTorch writes checkpoints as zip
// archives of stored tensors and deflated code records, with their CRC-32s, and reads them without
// checking those, so a byte flipped inside a tensor would load as a different model.
#pragma once

#include <cstdint>
#include <string>

namespace cdas {

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

// Throws InputError "<what> '<path>': ..." naming the entry whose bytes (stored, or deflated and
// inflated here) do not match their CRC-32, or what is malformed: no end record, entries outside
// the file, another compression method.
void check_zip_stored_crcs(const std::string& bytes, const std::string& path, const std::string& what);

}  // namespace cdas
