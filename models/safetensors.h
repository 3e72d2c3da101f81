// The safetensors file format (huggingface/safetensors): an 8-byte little-endian header length,
// a JSON header {name: {dtype, shape, data_offsets}, "__metadata__": {str: str}}, then one byte
// buffer that the tensors cover exactly, in header order. Readable with numpy alone.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace cdas {

struct SafetensorsFile {
  std::vector<std::pair<std::string, torch::Tensor>> tensors;  // in file order
  std::map<std::string, std::string> metadata;

  const torch::Tensor& at(const std::string& name) const;  // throws naming the file and tensor
  bool has(const std::string& name) const;
  std::string source;  // the path it was read from (for messages)
};

// Serialises tensors (F32, F64, I32, I64; moved to CPU, made contiguous). The metadata gains
// "fnv1a64": a hash of the data buffer, which read_safetensors checks.
std::string encode_safetensors(const std::vector<std::pair<std::string, torch::Tensor>>& tensors,
                               std::map<std::string, std::string> metadata = {});
void write_safetensors(const std::string& path, const std::vector<std::pair<std::string, torch::Tensor>>& tensors,
                       std::map<std::string, std::string> metadata = {});

// Throws std::runtime_error "<path>: corrupt safetensors file: ..." for a truncated file, a bad
// header, offsets that do not tile the buffer, or a hash mismatch.
// Refuses a file over max_bytes (default 2 GiB) before reading it.
SafetensorsFile read_safetensors(const std::string& path, std::uint64_t max_bytes = std::uint64_t(2) << 30);
SafetensorsFile decode_safetensors(const std::string& bytes, const std::string& source);

}  // namespace cdas
