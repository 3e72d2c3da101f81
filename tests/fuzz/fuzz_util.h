// Shared by the fuzz targets: a scratch folder per process (on tmpfs when there is one) and the
// rule for what a clean rejection is. A target lets anything else escape, so libFuzzer reports it.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>

namespace cdas::fuzz {

// Removed at a normal exit; never destroyed, so the exit handler can still read it.
inline const std::filesystem::path& scratch() {
  static const std::filesystem::path* dir = [] {
    const std::filesystem::path base = std::filesystem::exists("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path();
    auto* d = new std::filesystem::path(base / ("cdas_fuzz_" + std::to_string(::getpid())));
    std::filesystem::create_directories(*d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratch(), ec);
    });
    return d;
  }();
  return *dir;
}

inline void write_file(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

// With CDAS_FUZZ_VERBOSE set, a target prints each clean rejection (to check that its seeds reach
// the code past the first checks).
inline void rejected(const std::exception& e) {
  static const bool verbose = std::getenv("CDAS_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "rejected: %s\n", e.what());
}

// An input "TEXT\n<mark>\nREST" split into its text and the rest (empty without the mark).
inline std::pair<std::string, std::string> split_input(const std::uint8_t* data, std::size_t size, const std::string& mark) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string sep = "\n" + mark + "\n";
  const std::size_t at = text.find(sep);
  return {text.substr(0, at), at == std::string::npos ? std::string() : text.substr(at + sep.size())};
}

// Reads fuzz bytes as a stream of small integers; past the end it yields zeros, so every input
// decodes to something.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return pos_ >= size_; }
  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= std::uint32_t(byte()) << (8 * i);
    return v;
  }
  std::int64_t i64() {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t(byte()) << (8 * i);
    return static_cast<std::int64_t>(v);
  }
  // An integer that is usually small, sometimes an extreme: what breaks bounds checks.
  std::int64_t interesting() {
    switch (byte() % 8) {
      case 0: return -1;
      case 1: return 0;
      case 2: return static_cast<std::int64_t>(byte()) - 128;
      case 3: return static_cast<std::int64_t>(u32()) ;
      case 4: return static_cast<std::int32_t>(u32());
      case 5: return i64();
      case 6: return 1 << (byte() % 31);
      default: return byte();
    }
  }
  std::string rest() {
    std::string s(reinterpret_cast<const char*>(data_ + pos_), pos_ < size_ ? size_ - pos_ : 0);
    pos_ = size_;
    return s;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

}  // namespace cdas::fuzz
