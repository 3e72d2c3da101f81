// Fuzzes the safetensors decoder on raw bytes. A clean rejection is a std::runtime_error.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "fuzz_util.h"
#include "models/safetensors.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const cdas::SafetensorsFile f =
        cdas::decode_safetensors(std::string(reinterpret_cast<const char*>(data), size), "fuzz.safetensors");
    for (const auto& [name, t] : f.tensors) (void)t.sum();  // touch every byte the header claims
  } catch (const std::runtime_error& e) {
    cdas::fuzz::rejected(e);
  }
  return 0;
}
