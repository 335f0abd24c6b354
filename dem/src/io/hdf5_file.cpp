#include "io/hdf5_file.hpp"
#include "io/superblock.hpp"
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <unistd.h>

namespace fibredem::h5 {

template <>
hid_t native<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <>
hid_t native<int32_t>() {
  return H5T_NATIVE_INT32;
}
template <>
hid_t native<int64_t>() {
  return H5T_NATIVE_INT64;
}

namespace {

constexpr hsize_t kChunkRows = 256;  // rows per chunk of an extendible dataset

// FibreNet reports HDF5 failures as Error; the library's own stack printing is turned off.
void silence_hdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// File access in memory: the core driver without a backing store, grown 1 MiB at a time.
Handle memory_access() {
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (fapl >= 0 && (H5Pset_fapl_core(fapl, size_t{1} << 20, 0) < 0 ||
                    H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_LATEST) < 0)) {
    H5Pclose(fapl);
    return Handle(H5I_INVALID_HID, H5Pclose);
  }
  return Handle(fapl, H5Pclose);
}

}  // namespace

File::File(std::string path, hid_t id) : path_(std::move(path)), file_(id, H5Fclose) {}

File File::create(const std::string& path) {
  silence_hdf5();
  // The HDF5 1.10 file format checksums all metadata (object headers, chunk indices), so a
  // damaged file is reported as such instead of being parsed (and crashing the library).
  const Handle fapl = memory_access();
  const hid_t id = fapl.get() < 0 ? H5I_INVALID_HID
                                  : H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
  if (id < 0) throw Error(fmt::format("HDF5 file '{}': cannot be created", path));
  return File(path, id);
}

File File::open(const std::string& path) {
  silence_hdf5();
  if (std::filesystem::is_directory(path))
    throw Error(fmt::format("HDF5 file '{}': is a directory", path));
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw Error(fmt::format("HDF5 file '{}': missing, unreadable or not an HDF5 file", path));
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0)
    throw Error(fmt::format("HDF5 file '{}': cannot be opened (truncated or damaged?)", path));
  return File(path, id);
}

File File::edit(const std::string& path) {
  silence_hdf5();
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw Error(fmt::format("HDF5 file '{}': missing, unreadable or not an HDF5 file", path));
  const Handle fapl = memory_access();
  const hid_t id =
      fapl.get() < 0 ? H5I_INVALID_HID : H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.get());
  if (id < 0)
    throw Error(fmt::format("HDF5 file '{}': cannot be opened (truncated or damaged?)", path));
  return File(path, id);
}

void File::fail(const std::string& what) const {
  throw Error(fmt::format("HDF5 file '{}': {}", path_, what));
}

hid_t File::check(hid_t id, const std::string& what) const {
  if (id < 0) fail(what);
  return id;
}

void File::check_declared(const std::string& object, const std::string& attribute) const {
  if (layout_ && !layout::declared(*layout_, object, attribute))
    fail(attribute.empty()
             ? fmt::format(
                   "'{}' is not in the output layout (dem/src/io/output_layout.cpp): not written",
                   object)
             : fmt::format("attribute '{}' of '{}' is not in the output layout "
                           "(dem/src/io/output_layout.cpp): not written",
                           attribute, object));
}

bool File::exists(const std::string& object) const {
  // H5Lexists needs every parent to exist, so walk the path one component at a time.
  for (size_t end = object.find('/', 1);; end = object.find('/', end + 1)) {
    const std::string part = object.substr(0, end);
    if (part != "/" && H5Lexists(file_.get(), part.c_str(), H5P_DEFAULT) <= 0) return false;
    if (end == std::string::npos) return true;
  }
}

Handle File::with_parents() const {
  Handle lcpl(check(H5Pcreate(H5P_LINK_CREATE), "cannot create a property list"), H5Pclose);
  check(H5Pset_create_intermediate_group(lcpl.get(), 1), "cannot set a property list");
  return lcpl;
}

void File::group(const std::string& path) {
  if (exists(path)) return;
  check_declared(path);
  const Handle lcpl = with_parents();
  const Handle g(check(H5Gcreate2(file_.get(), path.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
                       "cannot create group '" + path + "'"),
                 H5Gclose);
}

void File::remove(const std::string& object) {
  if (exists(object))
    check(H5Ldelete(file_.get(), object.c_str(), H5P_DEFAULT), "cannot remove '" + object + "'");
}

namespace {

// Writes all of `bytes` to `path` (created or truncated), synced if `sync`; false with errno set.
bool write_all(const std::string& path, const std::vector<unsigned char>& bytes, bool sync) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = ENOSPC;
      const int e = errno;
      ::close(fd);
      errno = e;
      return false;
    }
    done += static_cast<size_t>(n);
  }
  if (sync && ::fdatasync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    errno = e;
    return false;
  }
  return ::close(fd) == 0;
}

// The rename of a file into `dir` survives a power loss once the directory is synced.
void sync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace

void File::commit(bool sync) {
  const auto now = std::chrono::steady_clock::now();
  sync = sync || std::chrono::duration<double>(now - synced_).count() >= kSyncInterval;
  check(H5Fflush(file_.get(), H5F_SCOPE_LOCAL), "cannot flush");
  const ssize_t size = H5Fget_file_image(file_.get(), nullptr, 0);
  if (size <= 0) fail("cannot take the file's image");
  std::vector<unsigned char> image(static_cast<size_t>(size));
  if (H5Fget_file_image(file_.get(), image.data(), image.size()) != size)
    fail("cannot take the file's image");
  mark_closed(image);
  const std::string part = path_ + ".part";
  if (!write_all(part, image, sync)) {
    const std::string reason = std::strerror(errno);
    std::error_code ignored;
    std::filesystem::remove(part, ignored);
    fail(fmt::format("cannot be written ({}); the file as last written is kept", reason));
  }
  std::error_code ec;
  std::filesystem::rename(part, path_, ec);
  if (ec) fail(fmt::format("cannot be renamed into place ({})", ec.message()));
  if (!sync) return;
  sync_directory(std::filesystem::path(path_).parent_path());
  synced_ = now;
}

void File::link_external(const std::string& link, const std::string& file) {
  check_declared(link);
  const Handle lcpl = with_parents();
  check(H5Lcreate_external(file.c_str(), "/", file_.get(), link.c_str(), lcpl.get(), H5P_DEFAULT),
        "cannot link '" + link + "' to '" + file + "'");
}

std::vector<std::string> File::members(const std::string& group) const {
  std::vector<std::string> names;
  if (!exists(group)) return names;
  const auto add = [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
    static_cast<std::vector<std::string>*>(out)->emplace_back(name);
    return 0;
  };
  check(H5Literate_by_name(file_.get(), group.c_str(), H5_INDEX_NAME, H5_ITER_INC, nullptr, add,
                           &names, H5P_DEFAULT),
        "cannot list group '" + group + "'");
  return names;
}

bool File::is_group(const std::string& object) const {
  const Handle o(check(H5Oopen(file_.get(), object.c_str(), H5P_DEFAULT),
                       "cannot open '" + object + "'"),
                 H5Oclose);
  return H5Iget_type(o.get()) == H5I_GROUP;
}

size_t File::rows(const std::string& dataset) const {
  const Handle d = open_dataset(dataset);
  const Handle space(check(H5Dget_space(d.get()), "cannot read the shape of '" + dataset + "'"),
                     H5Sclose);
  hsize_t dims[2] = {0, 0};
  if (H5Sget_simple_extent_ndims(space.get()) < 1 ||
      H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0)
    fail("cannot read the shape of '" + dataset + "'");
  return dims[0];
}

void File::truncate(const std::string& dataset, size_t rows) {
  const Handle d = open_dataset(dataset);
  const Handle space(check(H5Dget_space(d.get()), "cannot read the shape of '" + dataset + "'"),
                     H5Sclose);
  hsize_t dims[2] = {0, 0};
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 1 || H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0)
    fail("cannot read the shape of '" + dataset + "'");
  dims[0] = std::min<hsize_t>(dims[0], rows);
  check(H5Dset_extent(d.get(), dims), "cannot cut dataset '" + dataset + "'");
}

Handle File::open_dataset(const std::string& path) const {
  if (!exists(path)) fail("missing dataset '" + path + "'");
  return Handle(check(H5Dopen2(file_.get(), path.c_str(), H5P_DEFAULT),
                      "cannot open dataset '" + path + "'"),
                H5Dclose);
}

size_t File::shape(const Handle& dataset, const std::string& path, int cols) const {
  const Handle space(check(H5Dget_space(dataset.get()), "cannot read the shape of '" + path + "'"),
                     H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  hsize_t dims[2] = {0, 1};
  if (rank != (cols == 1 ? 1 : 2) || H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0 ||
      dims[1] != static_cast<hsize_t>(cols))
    fail(fmt::format("dataset '{}' is not an array of rows × {}", path, cols));
  return dims[0];
}

hsize_t File::file_bytes() const {
  hsize_t bytes = 0;
  return H5Fget_filesize(file_.get(), &bytes) < 0 ? 0 : bytes;
}

size_t File::rows_to_read(const Handle& dataset, const std::string& path, int cols) const {
  const size_t rows = shape(dataset, path, cols);
  // A damaged header may claim more rows than the file holds: refuse before allocating them.
  const Handle type(check(H5Dget_type(dataset.get()), "cannot read the type of '" + path + "'"),
                    H5Tclose);
  const size_t row_bytes = std::max<size_t>(1, H5Tget_size(type.get())) * static_cast<size_t>(cols);
  if (rows > file_bytes() / row_bytes)
    fail(fmt::format("dataset '{}' claims {} rows, more than the file holds", path, rows));
  return rows;
}

void File::read_dataset(const Handle& dataset, const std::string& path, hid_t type, void* buf,
                        size_t count) const {
  if (count > 0)
    check(H5Dread(dataset.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf),
          "cannot read dataset '" + path + "'");
}

Handle File::create_dataset(const std::string& path, hid_t type, size_t rows, int cols,
                            bool extendible) {
  check_declared(path);
  const std::string what = "cannot create dataset '" + path + "'";
  const int rank = cols == 1 ? 1 : 2;
  const hsize_t dims[2] = {rows, static_cast<hsize_t>(cols)};
  const hsize_t max[2] = {extendible ? H5S_UNLIMITED : rows, static_cast<hsize_t>(cols)};
  const hsize_t chunk[2] = {kChunkRows, static_cast<hsize_t>(cols)};
  const Handle space(check(H5Screate_simple(rank, dims, max), what), H5Sclose);
  const Handle lcpl = with_parents();
  const Handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), what), H5Pclose);
  if (extendible) check(H5Pset_chunk(dcpl.get(), rank, chunk), what);
  return Handle(check(H5Dcreate2(file_.get(), path.c_str(), type, space.get(), lcpl.get(),
                                 dcpl.get(), H5P_DEFAULT),
                      what),
                H5Dclose);
}

void File::write_raw(const std::string& path, hid_t type, const void* data, size_t rows, int cols,
                     bool extendible) {
  const std::string what = "cannot write dataset '" + path + "'";
  if (!extendible) {
    const Handle d = create_dataset(path, type, rows, cols, false);
    if (rows > 0) check(H5Dwrite(d.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), what);
    return;
  }
  // Extend by `rows` and write them into the new hyperslab.
  const Handle d = exists(path) ? open_dataset(path) : create_dataset(path, type, 0, cols, true);
  const hsize_t old = shape(d, path, cols);
  if (rows == 0) return;
  const int rank = cols == 1 ? 1 : 2;
  const hsize_t dims[2] = {rows, static_cast<hsize_t>(cols)};
  const hsize_t total[2] = {old + rows, static_cast<hsize_t>(cols)}, offset[2] = {old, 0};
  check(H5Dset_extent(d.get(), total), what);
  const Handle file_space(check(H5Dget_space(d.get()), what), H5Sclose);
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, offset, nullptr, dims, nullptr),
        what);
  const Handle mem_space(check(H5Screate_simple(rank, dims, nullptr), what), H5Sclose);
  check(H5Dwrite(d.get(), type, mem_space.get(), file_space.get(), H5P_DEFAULT, data), what);
}

namespace {
// A fixed-length, NUL-terminated UTF-8 string type of `size` bytes. Fixed rather than variable
// length: a damaged variable-length string can crash the HDF5 library as it reads the heap.
hid_t string_type(size_t size) {
  const hid_t t = H5Tcopy(H5T_C_S1);
  if (t >= 0 && (H5Tset_size(t, size) < 0 || H5Tset_strpad(t, H5T_STR_NULLTERM) < 0 ||
                 H5Tset_cset(t, H5T_CSET_UTF8) < 0)) {
    H5Tclose(t);
    return H5I_INVALID_HID;
  }
  return t;
}
}  // namespace

void File::write_text(const std::string& path, const std::string& text) {
  check_declared(path);
  const std::string what = "cannot write dataset '" + path + "'";
  const Handle type(check(string_type(text.size() + 1), what), H5Tclose);
  const Handle space(check(H5Screate(H5S_SCALAR), what), H5Sclose);
  const Handle d(check(H5Dcreate2(file_.get(), path.c_str(), type.get(), space.get(), H5P_DEFAULT,
                                  H5P_DEFAULT, H5P_DEFAULT),
                       what),
                 H5Dclose);
  check(H5Dwrite(d.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, text.c_str()), what);
}

bool File::has_attribute(const std::string& object, const std::string& name) const {
  return exists(object) &&
         H5Aexists_by_name(file_.get(), object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

void File::put_attribute(const std::string& object, const std::string& name, hid_t type,
                         const void* buf, size_t count) {
  check_declared(object, name);
  const std::string what = fmt::format("cannot write attribute '{}' of '{}'", name, object);
  const Handle obj(check(H5Oopen(file_.get(), object.c_str(), H5P_DEFAULT), what), H5Oclose);
  if (H5Aexists(obj.get(), name.c_str()) > 0) check(H5Adelete(obj.get(), name.c_str()), what);
  const hsize_t n = count;
  const Handle space(check(count == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr),
                           what),
                     H5Sclose);
  const Handle a(
      check(H5Acreate2(obj.get(), name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT), what),
      H5Aclose);
  check(H5Awrite(a.get(), type, buf), what);
}

void File::set_attribute(const std::string& object, const std::string& name, const std::string& v) {
  const Handle type(check(string_type(v.size() + 1), "cannot create a string type"), H5Tclose);
  put_attribute(object, name, type.get(), v.c_str(), 1);
}

Handle File::open_attribute(const std::string& object, const std::string& name,
                            size_t count) const {
  if (!has_attribute(object, name))
    fail(fmt::format("missing attribute '{}' of '{}'", name, object));
  Handle a(check(H5Aopen_by_name(file_.get(), object.c_str(), name.c_str(), H5P_DEFAULT,
                                 H5P_DEFAULT),
                 fmt::format("cannot open attribute '{}' of '{}'", name, object)),
           H5Aclose);
  const std::string what = fmt::format("cannot read attribute '{}' of '{}'", name, object);
  const Handle space(check(H5Aget_space(a.get()), what), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) != static_cast<hssize_t>(count))
    fail(fmt::format("attribute '{}' of '{}' does not hold {} value(s)", name, object, count));
  return a;
}

void File::get_attribute(const std::string& object, const std::string& name, hid_t type, void* buf,
                         size_t count) const {
  const Handle a = open_attribute(object, name, count);
  check(H5Aread(a.get(), type, buf),
        fmt::format("cannot read attribute '{}' of '{}'", name, object));
}

std::string File::string_attribute(const std::string& object, const std::string& name) const {
  const std::string what =
      fmt::format("attribute '{}' of '{}' is not a readable string", name, object);
  const Handle a = open_attribute(object, name, 1);
  const Handle stored(check(H5Aget_type(a.get()), what), H5Tclose);
  const size_t size = H5Tget_size(stored.get());
  if (H5Tget_class(stored.get()) != H5T_STRING || H5Tis_variable_str(stored.get()) != 0 ||
      size == 0 || size > file_bytes())
    fail(what);
  const Handle type(check(string_type(size), what), H5Tclose);
  std::string s(size, '\0');
  check(H5Aread(a.get(), type.get(), s.data()), what);
  s.resize(s.find('\0') == std::string::npos ? size : s.find('\0'));
  return s;
}

}  // namespace fibredem::h5
