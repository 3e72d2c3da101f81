#include "datasets/h5.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "core/errors.h"
#include "core/files.h"

namespace cdas::h5 {

namespace {
struct Quiet {
  Quiet() {
    // HDF5's exit handler closes what is still open, and crashes (1.10) on a file whose close
    // failed, after a full disk: an output's temporary file is removed, not closed, instead.
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are reported by exceptions
  }
};
void quiet() { static Quiet q; }

Handle check(hid_t id, herr_t (*close)(hid_t), const std::string& what) {
  if (id < 0) throw std::runtime_error(what);
  return Handle(id, close);
}
}  // namespace

std::string dims_string(const Dims& d) {
  std::string s = "[";
  for (size_t i = 0; i < d.size(); ++i) s += (i ? ", " : "") + std::to_string(d[i]);
  return s + "]";
}

hid_t File::dataset(const std::string& name) const {
  auto it = open_->find(name);
  if (it != open_->end()) return it->second.id();
  const hid_t id = H5Dopen2(file_.id(), name.c_str(), H5P_DEFAULT);
  if (id < 0) fail("no dataset '" + name + "'");
  return open_->emplace(name, Handle(id, H5Dclose)).first->second.id();
}

void File::fail(const std::string& what) const { throw InputError("HDF5 file '" + path_ + "': " + what); }

void File::fail_write(const std::string& what, int error) const {
  const std::string reason = error != 0 ? std::strerror(error) : "the HDF5 library reported an error";
  throw std::runtime_error("HDF5 file '" + path_ + "': " + what + ": " + reason);
}

// HDF5 may write a dataset's chunks or the file's metadata at any call: the errno of a failed
// write is taken from errno as it stands right after that call.
#define CDAS_H5_WRITE(call, what)      \
  do {                                 \
    errno = 0;                         \
    if ((call) < 0) fail_write(what, errno); \
  } while (0)

File File::create(const std::string& path) {
  quiet();
  File f;
  f.path_ = path;
  f.open_ = std::make_shared<std::map<std::string, Handle>>();
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) f.fail("cannot create file");
  f.file_ = Handle(id, H5Fclose);
  return f;
}

// quiet() comes first: the H5F_ACC_* macros start the library, and H5dont_atexit must precede that.
File File::open_read(const std::string& path) {
  quiet();
  return open_existing(path, H5F_ACC_RDONLY);
}

File File::open_write(const std::string& path) {
  quiet();
  return open_existing(path, H5F_ACC_RDWR);
}

File File::open_existing(const std::string& path, unsigned flags) {
  quiet();
  File f;
  f.path_ = path;
  f.open_ = std::make_shared<std::map<std::string, Handle>>();
  require_regular_file(path, "HDF5 file");
  if (H5Fis_hdf5(path.c_str()) <= 0) f.fail("not an HDF5 file (corrupt or truncated)");
  const hid_t id = H5Fopen(path.c_str(), flags, H5P_DEFAULT);
  if (id < 0) f.fail("cannot be opened: the file is truncated or corrupt");
  f.file_ = Handle(id, H5Fclose);
  return f;
}

void File::create_dataset_raw(const std::string& name, const Dims& dims, hid_t type, int deflate) {
  Handle space = check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
                       "HDF5 file '" + path_ + "': bad shape for '" + name + "'");
  Handle plist = check(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "H5Pcreate failed");
  bool any_zero = false;
  for (auto d : dims) any_zero |= d == 0;
  if (!dims.empty() && !any_zero) {
    // Chunks of whole rows, about 256 KiB each.
    Dims chunk = dims;
    hsize_t row_bytes = H5Tget_size(type);
    for (size_t i = 1; i < dims.size(); ++i) row_bytes *= dims[i];
    chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(dims[0], (256 * 1024) / std::max<hsize_t>(1, row_bytes)));
    H5Pset_chunk(plist.id(), static_cast<int>(chunk.size()), chunk.data());
    if (deflate > 0) {
      H5Pset_shuffle(plist.id());
      H5Pset_deflate(plist.id(), static_cast<unsigned>(deflate));
    }
  }
  Handle ds = check(H5Dcreate2(file_.id(), name.c_str(), type, space.id(), H5P_DEFAULT, plist.id(), H5P_DEFAULT),
                    H5Dclose, "HDF5 file '" + path_ + "': cannot create dataset '" + name + "'");
  open_->emplace(name, std::move(ds));
}

void File::write_rows_raw(const std::string& name, hsize_t first, hsize_t rows, hid_t type, const void* data) {
  if (rows == 0) return;
  const hid_t ds = dataset(name);
  Handle space = check(H5Dget_space(ds), H5Sclose, "H5Dget_space failed");
  const int rank = H5Sget_simple_extent_ndims(space.id());
  Dims d(static_cast<size_t>(rank));
  H5Sget_simple_extent_dims(space.id(), d.data(), nullptr);
  if (rank == 0 || first + rows > d[0]) fail("rows out of range in '" + name + "'");
  Dims start(d.size(), 0), count = d;
  start[0] = first;
  count[0] = rows;
  H5Sselect_hyperslab(space.id(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle mem = check(H5Screate_simple(rank, count.data(), nullptr), H5Sclose, "H5Screate failed");
  CDAS_H5_WRITE(H5Dwrite(ds, type, mem.id(), space.id(), H5P_DEFAULT, data), "cannot write '" + name + "'");
}

void File::read_rows_raw(const std::string& name, hsize_t first, hsize_t rows, hid_t type, void* data) const {
  const hid_t ds = dataset(name);
  // HDF5 would convert any number type to any other (float64 ids truncated, int32 rewards widened):
  // a dataset is read only as the kind and size of number it was written as.
  {
    Handle stored = check(H5Dget_type(ds), H5Tclose, "H5Dget_type failed");
    const H5T_class_t have = H5Tget_class(stored.id()), want = H5Tget_class(type);
    const size_t have_size = H5Tget_size(stored.id()), want_size = H5Tget_size(type);
    auto kind = [](H5T_class_t c, size_t bytes) {
      const std::string k = c == H5T_INTEGER ? "integer" : c == H5T_FLOAT ? "float" : "non-numeric";
      return k + " (" + std::to_string(bytes) + " bytes)";
    };
    if (have != want || have_size != want_size)
      fail("dataset '" + name + "' is stored as " + kind(have, have_size) + " numbers; expected " + kind(want, want_size));
  }
  Handle space = check(H5Dget_space(ds), H5Sclose, "H5Dget_space failed");
  const int rank = H5Sget_simple_extent_ndims(space.id());
  Dims d(static_cast<size_t>(rank));
  H5Sget_simple_extent_dims(space.id(), d.data(), nullptr);
  if (rank == 0) {
    if (H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) fail("read failed for '" + name + "'");
    return;
  }
  if (first + rows > d[0]) fail("rows out of range in '" + name + "'");
  if (rows == 0) return;
  Dims start(d.size(), 0), count = d;
  start[0] = first;
  count[0] = rows;
  H5Sselect_hyperslab(space.id(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle mem = check(H5Screate_simple(rank, count.data(), nullptr), H5Sclose, "H5Screate failed");
  if (H5Dread(ds, type, mem.id(), space.id(), H5P_DEFAULT, data) < 0)
    fail("dataset '" + name + "' cannot be read: the file is truncated or corrupt");
}

bool File::has_dataset(const std::string& name) const {
  return H5Lexists(file_.id(), name.c_str(), H5P_DEFAULT) > 0;
}

Dims File::dims(const std::string& name) const {
  if (!has_dataset(name)) fail("missing dataset '" + name + "'");
  Handle space = check(H5Dget_space(dataset(name)), H5Sclose, "H5Dget_space failed");
  const int rank = H5Sget_simple_extent_ndims(space.id());
  Dims d(static_cast<size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space.id(), d.data(), nullptr);
  return d;
}

bool File::has_attr(const std::string& name) const { return H5Aexists(file_.id(), name.c_str()) > 0; }

void File::set_attr(const std::string& name, const std::string& value) {
  if (has_attr(name) && H5Adelete(file_.id(), name.c_str()) < 0) fail("cannot replace attribute '" + name + "'");
  Handle type = check(H5Tcopy(H5T_C_S1), H5Tclose, "H5Tcopy failed");
  H5Tset_size(type.id(), std::max<size_t>(1, value.size()));
  H5Tset_cset(type.id(), H5T_CSET_UTF8);
  Handle space = check(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate failed");
  Handle a = check(H5Acreate2(file_.id(), name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                   "HDF5 file '" + path_ + "': cannot create attribute '" + name + "'");
  std::string padded = value.empty() ? std::string(1, '\0') : value;
  if (H5Awrite(a.id(), type.id(), padded.data()) < 0) fail("cannot write attribute '" + name + "'");
}

void File::set_attr(const std::string& name, std::int64_t value) {
  if (has_attr(name) && H5Adelete(file_.id(), name.c_str()) < 0) fail("cannot replace attribute '" + name + "'");
  Handle space = check(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate failed");
  Handle a = check(H5Acreate2(file_.id(), name.c_str(), H5T_NATIVE_INT64, space.id(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose, "HDF5 file '" + path_ + "': cannot create attribute '" + name + "'");
  H5Awrite(a.id(), H5T_NATIVE_INT64, &value);
}

void File::set_attr(const std::string& name, double value) {
  if (has_attr(name) && H5Adelete(file_.id(), name.c_str()) < 0) fail("cannot replace attribute '" + name + "'");
  Handle space = check(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate failed");
  Handle a = check(H5Acreate2(file_.id(), name.c_str(), H5T_NATIVE_DOUBLE, space.id(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose, "HDF5 file '" + path_ + "': cannot create attribute '" + name + "'");
  H5Awrite(a.id(), H5T_NATIVE_DOUBLE, &value);
}

Handle File::open_scalar_attr(const std::string& name) const {
  if (!has_attr(name)) fail("missing attribute '" + name + "'");
  Handle a = check(H5Aopen(file_.id(), name.c_str(), H5P_DEFAULT), H5Aclose, "cannot open attribute " + name);
  Handle space = check(H5Aget_space(a.id()), H5Sclose, "cannot read the shape of attribute '" + name + "'");
  if (H5Sget_simple_extent_npoints(space.id()) != 1)
    fail("attribute '" + name + "' is not a single value (it holds " +
         std::to_string(H5Sget_simple_extent_npoints(space.id())) + ")");
  return a;
}

std::string File::attr_string(const std::string& name) const {
  Handle a = open_scalar_attr(name);
  Handle type = check(H5Aget_type(a.id()), H5Tclose, "H5Aget_type failed");
  if (H5Tget_class(type.id()) != H5T_STRING) fail("attribute '" + name + "' is not a string");
  if (H5Tis_variable_str(type.id()) > 0) {
    char* buf = nullptr;
    Handle mem = check(H5Tcopy(H5T_C_S1), H5Tclose, "H5Tcopy failed");
    H5Tset_size(mem.id(), H5T_VARIABLE);
    if (H5Aread(a.id(), mem.id(), &buf) < 0) fail("cannot read attribute '" + name + "'");
    std::string s = buf ? buf : "";
    H5free_memory(buf);
    return s;
  }
  const size_t size = H5Tget_size(type.id());
  std::string s(size, '\0');
  if (H5Aread(a.id(), type.id(), s.data()) < 0) fail("cannot read attribute '" + name + "'");
  const auto end = s.find('\0');
  if (end != std::string::npos) s.resize(end);
  return s;
}

std::int64_t File::attr_int(const std::string& name) const {
  Handle a = open_scalar_attr(name);
  std::int64_t v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_INT64, &v) < 0) fail("attribute '" + name + "' is not an integer");
  return v;
}

double File::attr_double(const std::string& name) const {
  Handle a = open_scalar_attr(name);
  double v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v) < 0) fail("attribute '" + name + "' is not a number");
  return v;
}

void File::flush() { CDAS_H5_WRITE(H5Fflush(file_.id(), H5F_SCOPE_GLOBAL), "cannot write to the file"); }

void File::close() {
  if (open_) {  // datasets before the file
    for (auto& kv : *open_) {
      const hid_t id = kv.second.release();
      CDAS_H5_WRITE(H5Dclose(id), "cannot write '" + kv.first + "'");
    }
    open_->clear();
  }
  if (file_.valid()) CDAS_H5_WRITE(H5Fclose(file_.release()), "cannot write to the file");
}

}  // namespace cdas::h5
