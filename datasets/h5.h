// A small RAII layer over the HDF5 C API: files, chunked + deflated datasets written and read by
// rows (the first dimension), and scalar attributes. Errors throw std::runtime_error naming the
// file and the dataset.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace cdas::h5 {

class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = -1;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t id() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = -1;
  }
  hid_t release() {  // the caller closes it
    const hid_t id = id_;
    id_ = -1;
    return id;
  }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

using Dims = std::vector<hsize_t>;

template <typename T>
hid_t native_type();
template <>
inline hid_t native_type<std::int32_t>() { return H5T_NATIVE_INT32; }
template <>
inline hid_t native_type<std::uint8_t>() { return H5T_NATIVE_UINT8; }
template <>
inline hid_t native_type<float>() { return H5T_NATIVE_FLOAT; }
template <>
inline hid_t native_type<double>() { return H5T_NATIVE_DOUBLE; }

class File {
 public:
  static File create(const std::string& path);  // truncates
  static File open_read(const std::string& path);
  static File open_write(const std::string& path);  // an existing file, to change in place
  const std::string& path() const { return path_; }
  hid_t id() const { return file_.id(); }

  template <typename T>
  void create_dataset(const std::string& name, const Dims& dims, int deflate = 4) {
    create_dataset_raw(name, dims, native_type<T>(), deflate);
  }
  // Writes rows [first, first + rows) of a dataset; `data` holds rows * (product of other dims).
  template <typename T>
  void write_rows(const std::string& name, hsize_t first, hsize_t rows, const T* data) {
    write_rows_raw(name, first, rows, native_type<T>(), data);
  }
  template <typename T>
  std::vector<T> read_rows(const std::string& name, hsize_t first, hsize_t rows) const {
    const Dims d = dims(name);
    hsize_t per_row = 1;
    for (size_t i = 1; i < d.size(); ++i) per_row *= d[i];
    std::vector<T> out(static_cast<size_t>(rows * per_row));
    read_rows_raw(name, first, rows, native_type<T>(), out.data());
    return out;
  }
  template <typename T>
  std::vector<T> read_all(const std::string& name) const {
    const Dims d = dims(name);
    return read_rows<T>(name, 0, d.empty() ? 1 : d[0]);
  }

  bool has_dataset(const std::string& name) const;
  Dims dims(const std::string& name) const;

  bool has_attr(const std::string& name) const;
  // set_attr creates the attribute, or replaces one of that name.
  void set_attr(const std::string& name, const std::string& value);
  void set_attr(const std::string& name, std::int64_t value);
  void set_attr(const std::string& name, double value);
  std::string attr_string(const std::string& name) const;
  std::int64_t attr_int(const std::string& name) const;
  double attr_double(const std::string& name) const;
  void flush();
  void close();

 private:
  void create_dataset_raw(const std::string& name, const Dims& dims, hid_t type, int deflate);
  void write_rows_raw(const std::string& name, hsize_t first, hsize_t rows, hid_t type, const void* data);
  static File open_existing(const std::string& path, unsigned flags);
  void read_rows_raw(const std::string& name, hsize_t first, hsize_t rows, hid_t type, void* data) const;
  [[noreturn]] void fail(const std::string& what) const;  // bad content: InputError (exit 2)
  // A failed write (full disk, quota, I/O error): std::runtime_error (exit 1) with strerror(error).
  [[noreturn]] void fail_write(const std::string& what, int error) const;
  Handle open_scalar_attr(const std::string& name) const;
  hid_t dataset(const std::string& name) const;  // opened once and kept: the chunk cache survives
  Handle file_;
  std::shared_ptr<std::map<std::string, Handle>> open_;  // declared after file_: closed first
  std::string path_;
};

std::string dims_string(const Dims& d);

}  // namespace cdas::h5
