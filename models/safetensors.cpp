#include "models/safetensors.h"

#include "core/hash.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/errors.h"
#include "core/files.h"

namespace cdas {

namespace {

const char* dtype_name(torch::ScalarType t) {
  switch (t) {
    case torch::kFloat32: return "F32";
    case torch::kFloat64: return "F64";
    case torch::kInt32: return "I32";
    case torch::kInt64: return "I64";
    default: throw std::invalid_argument(std::string("safetensors: unsupported dtype ") + c10::toString(t));
  }
}

bool dtype_from_name(const std::string& name, torch::ScalarType& t) {
  if (name == "F32") t = torch::kFloat32;
  else if (name == "F64") t = torch::kFloat64;
  else if (name == "I32") t = torch::kInt32;
  else if (name == "I64") t = torch::kInt64;
  else return false;
  return true;
}

}  // namespace

bool SafetensorsFile::has(const std::string& name) const {
  for (const auto& [n, t] : tensors)
    if (n == name) return true;
  return false;
}

const torch::Tensor& SafetensorsFile::at(const std::string& name) const {
  for (const auto& [n, t] : tensors)
    if (n == name) return t;
  throw InputError(source + ": no tensor '" + name + "'");
}

std::string encode_safetensors(const std::vector<std::pair<std::string, torch::Tensor>>& tensors,
                               std::map<std::string, std::string> metadata) {
  std::vector<torch::Tensor> contiguous;
  size_t total = 0;
  for (const auto& [name, tensor] : tensors) {
    if (name == "__metadata__") throw std::invalid_argument("safetensors: '__metadata__' is not a tensor name");
    contiguous.push_back(tensor.detach().cpu().contiguous());
    total += static_cast<size_t>(contiguous.back().numel()) * contiguous.back().element_size();
  }
  std::string data;
  data.reserve(total);
  nlohmann::ordered_json header;
  for (size_t i = 0; i < tensors.size(); ++i) {
    const std::string& name = tensors[i].first;
    const torch::Tensor& t = contiguous[i];
    const size_t bytes = static_cast<size_t>(t.numel()) * t.element_size();
    const size_t begin = data.size();
    data.append(static_cast<const char*>(t.data_ptr()), bytes);
    header[name] = {{"dtype", dtype_name(t.scalar_type())}, {"shape", t.sizes().vec()}, {"data_offsets", {begin, begin + bytes}}};
  }
  metadata["fnv1a64"] = std::to_string(fnv1a64(data.data(), data.size()));
  nlohmann::ordered_json meta(metadata);
  nlohmann::ordered_json full;
  full["__metadata__"] = meta;
  for (auto& [k, v] : header.items()) full[k] = v;
  std::string h = full.dump();
  h.append((8 - h.size() % 8) % 8, ' ');  // the data buffer starts 8-byte aligned
  std::string out(8, '\0');
  std::uint64_t n = h.size();
  for (int i = 0; i < 8; ++i) out[static_cast<size_t>(i)] = static_cast<char>((n >> (8 * i)) & 0xff);
  out.reserve(8 + h.size() + data.size());
  return out.append(h).append(data);
}

void write_safetensors(const std::string& path, const std::vector<std::pair<std::string, torch::Tensor>>& tensors,
                       std::map<std::string, std::string> metadata) {
  write_file_atomic(path, encode_safetensors(tensors, std::move(metadata)));
}

SafetensorsFile decode_safetensors(const std::string& bytes, const std::string& source) {
  auto corrupt = [&](const std::string& why) { return InputError(source + ": corrupt safetensors file: " + why); };
  if (bytes.size() < 8) throw corrupt("shorter than its 8-byte header length");
  std::uint64_t n = 0;
  for (int i = 0; i < 8; ++i) n |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[static_cast<size_t>(i)])) << (8 * i);
  if (n > bytes.size() - 8) throw corrupt("header length " + std::to_string(n) + " exceeds the file size " + std::to_string(bytes.size()));
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(bytes.begin() + 8, bytes.begin() + 8 + static_cast<std::ptrdiff_t>(n));
  } catch (const nlohmann::json::exception& e) {
    throw corrupt(std::string("header is not JSON (") + e.what() + ")");
  }
  if (!header.is_object()) throw corrupt("header is not a JSON object");
  const char* data = bytes.data() + 8 + n;
  const size_t data_size = bytes.size() - 8 - static_cast<size_t>(n);
  SafetensorsFile f;
  f.source = source;
  struct Entry { size_t begin, end; std::string name; torch::ScalarType dtype; std::vector<int64_t> shape; };
  std::vector<Entry> entries;
  try {
    for (auto it = header.begin(); it != header.end(); ++it) {
      if (it.key() == "__metadata__") {
        for (auto m = it.value().begin(); m != it.value().end(); ++m) f.metadata[m.key()] = m.value().get<std::string>();
        continue;
      }
      Entry e;
      e.name = it.key();
      if (!dtype_from_name(it.value().at("dtype").get<std::string>(), e.dtype))
        throw corrupt("tensor '" + e.name + "' has unsupported dtype " + it.value().at("dtype").dump());
      e.shape = it.value().at("shape").get<std::vector<int64_t>>();
      const auto off = it.value().at("data_offsets").get<std::vector<size_t>>();
      if (off.size() != 2 || off[0] > off[1] || off[1] > data_size)
        throw corrupt("tensor '" + e.name + "' has data offsets outside the " + std::to_string(data_size) + "-byte buffer");
      int64_t numel = 1;
      for (auto d : e.shape) {
        if (d < 0) throw corrupt("tensor '" + e.name + "' has a negative dimension");
        numel *= d;
      }
      if (static_cast<size_t>(numel) * c10::elementSize(e.dtype) != off[1] - off[0])
        throw corrupt("tensor '" + e.name + "' has " + std::to_string(off[1] - off[0]) + " bytes for its shape");
      e.begin = off[0];
      e.end = off[1];
      entries.push_back(std::move(e));
    }
  } catch (const nlohmann::json::exception& e) {
    throw corrupt(std::string("malformed tensor entry (") + e.what() + ")");
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.begin < b.begin; });
  size_t covered = 0;
  for (const auto& e : entries) {
    if (e.begin != covered) throw corrupt("tensor '" + e.name + "' does not follow the previous tensor (a hole or an overlap)");
    covered = e.end;
  }
  if (covered != data_size) throw corrupt("the tensors cover " + std::to_string(covered) + " of " + std::to_string(data_size) + " data bytes");
  auto hash = f.metadata.find("fnv1a64");
  if (hash != f.metadata.end() && hash->second != std::to_string(fnv1a64(data, data_size)))
    throw corrupt("the data does not match its fnv1a64 hash (damaged bytes)");
  for (const auto& e : entries) {
    auto t = torch::empty(e.shape, torch::TensorOptions().dtype(e.dtype));
    if (e.end > e.begin) std::memcpy(t.data_ptr(), data + e.begin, e.end - e.begin);
    f.tensors.emplace_back(e.name, t);
  }
  return f;
}

SafetensorsFile read_safetensors(const std::string& path, std::uint64_t max_bytes) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path + ": cannot read safetensors file (" + ec.message() + ")");
  // The size and the header are checked before the data is read, so a huge or crafted file
  // costs nothing but this check.
  if (size > max_bytes)
    throw InputError(path + ": safetensors file of " + std::to_string(size) + " bytes, more than the " +
                             std::to_string(max_bytes) + " bytes a model file of this project may have");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read safetensors file");
  std::string bytes(8, '\0');
  in.read(bytes.data(), 8);
  if (in.gcount() == 8) {
    std::uint64_t n = 0;
    for (int i = 0; i < 8; ++i) n |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[static_cast<size_t>(i)])) << (8 * i);
    if (n > size - 8)
      throw InputError(path + ": corrupt safetensors file: header length " + std::to_string(n) +
                               " exceeds the file size " + std::to_string(size));
  }
  bytes.resize(static_cast<size_t>(size));
  if (size > 8) in.read(bytes.data() + 8, static_cast<std::streamsize>(size - 8));
  if (static_cast<std::uint64_t>(in.gcount()) + 8 != size && size > 8)
    throw InputError(path + ": safetensors file changed size while read");
  return decode_safetensors(bytes, path);
}

}  // namespace cdas
