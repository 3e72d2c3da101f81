// The CRC-32 check of the zip archives that checkpoints are (core/zip_check.h).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/zip_check.h"

#include <zlib.h>

using namespace cdas;

namespace {

void put(std::string& s, std::uint64_t v, int width) {
  for (int k = 0; k < width; ++k) s.push_back(static_cast<char>((v >> (8 * k)) & 0xFF));
}

// Raw deflate (zip's method 8).
std::string deflated(const std::string& text) {
  z_stream z{};
  deflateInit2(&z, Z_BEST_COMPRESSION, Z_DEFLATED, -MAX_WBITS, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&z, static_cast<uLong>(text.size())), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  z.avail_in = static_cast<uInt>(text.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

struct Entry {
  std::string name, original;
  int method = 0;  // 0 stored, 8 deflated, others as given (stored bytes)
};

// A zip laid out as LibTorch writes one: local headers with their data, the central directory,
// the end record.
std::string stored_zip(const std::vector<Entry>& entries) {
  std::string out, directory;
  for (const auto& [name, original, method] : entries) {
    const std::string data = method == 8 ? deflated(original) : original;
    const std::uint32_t crc = crc32(original.data(), original.size());
    const std::size_t local = out.size();
    put(out, 0x04034b50, 4), put(out, 20, 2), put(out, 0, 2), put(out, method, 2), put(out, 0, 4);
    put(out, crc, 4), put(out, data.size(), 4), put(out, original.size(), 4), put(out, name.size(), 2), put(out, 0, 2);
    out += name + data;
    put(directory, 0x02014b50, 4), put(directory, 20, 2), put(directory, 20, 2), put(directory, 0, 2);
    put(directory, method, 2), put(directory, 0, 4), put(directory, crc, 4), put(directory, data.size(), 4);
    put(directory, original.size(), 4), put(directory, name.size(), 2), put(directory, 0, 2), put(directory, 0, 2);
    put(directory, 0, 2), put(directory, 0, 2), put(directory, 0, 4), put(directory, local, 4);
    directory += name;
  }
  const std::size_t at = out.size();
  out += directory;
  put(out, 0x06054b50, 4), put(out, 0, 2), put(out, 0, 2), put(out, entries.size(), 2), put(out, entries.size(), 2);
  put(out, directory.size(), 4), put(out, at, 4), put(out, 0, 2);
  return out;
}

std::string refusal(const std::string& bytes) {
  try {
    check_zip_stored_crcs(bytes, "m.pt", "checkpoint");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ZipCheck, Crc32OfTheStandardCheckString) {
  EXPECT_EQ(crc32("123456789", 9), 0xCBF43926u);
  EXPECT_EQ(crc32("", 0), 0u);
  EXPECT_EQ(crc32("6789", 4, crc32("12345", 5)), 0xCBF43926u);  // continued over pieces
}

TEST(ZipCheck, AnIntactArchivePassesAndAFlippedDataByteIsNamed) {
  const std::string code(400, 'c');
  const std::string zip = stored_zip({{"a/data/0", std::string(64, '\x11')}, {"a/data/1", "weights"}, {"a/code", code, 8}});
  EXPECT_EQ(refusal(zip), "");
  std::string flipped = zip;
  flipped[zip.find("weights") + 3] ^= 0x01;
  const std::string says = refusal(flipped);
  EXPECT_NE(says.find("checkpoint 'm.pt'"), std::string::npos) << says;
  EXPECT_NE(says.find("'a/data/1' does not match its CRC-32"), std::string::npos) << says;
  // A byte of the deflated entry: it no longer inflates, or inflates to other bytes.
  std::string in_code = zip;
  in_code[zip.find("a/code") + 6 + 2] ^= 0x10;
  EXPECT_NE(refusal(in_code).find("'a/code'"), std::string::npos) << refusal(in_code);
}

TEST(ZipCheck, TruncatedCompressedAndForeignFilesAreRefused) {
  const std::string zip = stored_zip({{"x", "0123456789"}});
  EXPECT_NE(refusal(zip.substr(0, zip.size() / 2)).find("no end record"), std::string::npos);
  EXPECT_EQ(refusal(stored_zip({{"x", "0123456789", 8}})), "");
  EXPECT_NE(refusal("short").find("too short"), std::string::npos);
  EXPECT_NE(refusal(std::string(100, 'z')).find("no end record"), std::string::npos);
  EXPECT_NE(refusal(stored_zip({{"x", "0123456789", 12}})).find("compression method 12"), std::string::npos);
  // The directory's offset of the local header pointing past the end.
  std::string far = zip;
  const std::size_t entry = far.find("\x50\x4b\x01\x02");
  far[entry + 45] = '\x7f';
  EXPECT_NE(refusal(far).find("outside the file"), std::string::npos) << refusal(far);
}
