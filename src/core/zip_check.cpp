#include "core/zip_check.h"

#include <zlib.h>

#include <array>
#include <vector>

#include "core/errors.h"

namespace cdas {

namespace {

std::array<std::uint32_t, 256> crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}

// Little-endian fields of the archive, each read only inside it.
class ZipBytes {
 public:
  ZipBytes(const std::string& bytes, const std::string& path, const std::string& what)
      : b_(bytes), prefix_(what + " '" + path + "': ") {}

  void need(std::uint64_t at, std::uint64_t len) const {
    if (at > b_.size() || len > b_.size() - at) fail("a zip record points outside the file (truncated or damaged)");
  }
  std::uint64_t u(std::uint64_t at, int width) const {
    need(at, static_cast<std::uint64_t>(width));
    std::uint64_t v = 0;
    for (int k = width - 1; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(b_[at + static_cast<std::uint64_t>(k)]);
    return v;
  }
  std::uint64_t size() const { return b_.size(); }
  const char* data(std::uint64_t at) const { return b_.data() + at; }
  [[noreturn]] void fail(const std::string& why) const { throw InputError(prefix_ + why); }

 private:
  const std::string& b_;
  std::string prefix_;
};

constexpr std::uint32_t kEndRecord = 0x06054b50, kZip64End = 0x06064b50, kZip64Locator = 0x07064b50,
                        kCentralEntry = 0x02014b50, kLocalHeader = 0x04034b50;

// The CRC-32 of a raw deflate stream's inflated bytes; false when the stream is damaged or does not
// inflate to `size` bytes.
bool inflated_crc(const char* data, std::uint64_t stored, std::uint64_t size, std::uint32_t& crc) {
  z_stream z{};
  if (inflateInit2(&z, -MAX_WBITS) != Z_OK) return false;
  std::vector<unsigned char> out(64 * 1024);
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data));
  z.avail_in = static_cast<uInt>(stored);
  std::uint64_t produced = 0;
  crc = 0;
  int rc = Z_OK;
  while (rc == Z_OK) {
    z.next_out = out.data();
    z.avail_out = static_cast<uInt>(out.size());
    rc = inflate(&z, Z_NO_FLUSH);
    const std::size_t n = out.size() - z.avail_out;
    produced += n;
    crc = cdas::crc32(out.data(), n, crc);
    if (rc == Z_BUF_ERROR && z.avail_in == 0) break;
  }
  inflateEnd(&z);
  return rc == Z_STREAM_END && produced == size;
}

}  // namespace

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc) {
  static const std::array<std::uint32_t, 256> table = crc_table();
  const auto* p = static_cast<const unsigned char*>(data);
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) crc = table[(crc ^ p[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

void check_zip_stored_crcs(const std::string& bytes, const std::string& path, const std::string& what) {
  const ZipBytes z(bytes, path, what);
  if (z.size() < 22) z.fail("not a zip archive (too short; truncated or not a checkpoint)");
  // The end record is the last 22 bytes plus a comment of at most 65,535.
  std::uint64_t end = z.size() - 22;
  const std::uint64_t lowest = end > 65535 ? end - 65535 : 0;
  while (z.u(end, 4) != kEndRecord) {
    if (end == lowest) z.fail("not a zip archive (no end record; truncated or not a checkpoint)");
    --end;
  }
  std::uint64_t entries = z.u(end + 10, 2), directory = z.u(end + 16, 4);
  if (entries == 0xFFFF || directory == 0xFFFFFFFF) {
    if (end < 20 || z.u(end - 20, 4) != kZip64Locator) z.fail("a zip64 archive without its locator (damaged)");
    const std::uint64_t end64 = z.u(end - 20 + 8, 8);
    if (z.u(end64, 4) != kZip64End) z.fail("a zip64 end record is missing (damaged)");
    entries = z.u(end64 + 32, 8);
    directory = z.u(end64 + 48, 8);
  }
  std::uint64_t at = directory;
  for (std::uint64_t e = 0; e < entries; ++e) {
    if (z.u(at, 4) != kCentralEntry) z.fail("zip entry " + std::to_string(e) + " of the central directory is damaged");
    const auto method = z.u(at + 10, 2);
    const auto crc = static_cast<std::uint32_t>(z.u(at + 16, 4));
    std::uint64_t stored = z.u(at + 20, 4), size = z.u(at + 24, 4), local = z.u(at + 42, 4);
    const std::uint64_t name_len = z.u(at + 28, 2), extra_len = z.u(at + 30, 2), comment_len = z.u(at + 32, 2);
    z.need(at + 46, name_len + extra_len);
    const std::string name(z.data(at + 46), static_cast<std::size_t>(name_len));
    // Zip64 sizes and offset, in this order, for the fields that hold 0xFFFFFFFF.
    for (std::uint64_t x = at + 46 + name_len; x + 4 <= at + 46 + name_len + extra_len;) {
      const auto id = z.u(x, 2), len = z.u(x + 2, 2);
      if (id == 0x0001) {
        std::uint64_t f = x + 4;
        if (size == 0xFFFFFFFF) size = z.u(f, 8), f += 8;
        if (stored == 0xFFFFFFFF) stored = z.u(f, 8), f += 8;
        if (local == 0xFFFFFFFF) local = z.u(f, 8);
      }
      x += 4 + len;
    }
    if (method != 0 && method != 8)
      z.fail("zip entry '" + name + "' uses compression method " + std::to_string(method) +
             " (a checkpoint's entries are stored or deflated; damaged, or not written by cdas)");
    if (method == 0 && stored != size) z.fail("zip entry '" + name + "' has two sizes (damaged)");
    if (z.u(local, 4) != kLocalHeader) z.fail("zip entry '" + name + "' has no local header (damaged)");
    const std::uint64_t data = local + 30 + z.u(local + 26, 2) + z.u(local + 28, 2);
    if (data > z.size() || stored > z.size() - data)
      z.fail("zip entry '" + name + "' runs past the end of the file (truncated)");
    std::uint32_t actual = 0;
    if (method == 0)
      actual = crc32(z.data(data), static_cast<std::size_t>(size));
    else if (!inflated_crc(z.data(data), stored, size, actual))
      z.fail("zip entry '" + name + "' does not inflate to its " + std::to_string(size) + " bytes (the file is damaged)");
    if (actual != crc) z.fail("zip entry '" + name + "' does not match its CRC-32 (the file is damaged)");
    at += 46 + name_len + extra_len + comment_len;
  }
}

}  // namespace cdas
