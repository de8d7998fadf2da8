#include "cfgail/data/hdf5_io.h"

#include <algorithm>
#include <utility>

#include "cfgail/core/error.h"
#include "cfgail/core/memory.h"

namespace cfgail::data {
namespace {

// the in-memory driver's growth step, and the name it gives its files: one that names no file on
// disk (opening an image fails where the name is an existing file)
constexpr size_t kImageIncrement = 1 << 20;
constexpr const char* kImageName = "/nonexistent/cfgail/in-memory.hdf5";

// the most specific message on libhdf5's error stack: the OS's words where the file driver left
// them ("error message = '...'"), else the innermost description; "" for an empty stack
std::string Hdf5Reason() {
  std::string reason;
  const auto innermost = [](unsigned, const H5E_error2_t* error, void* data) -> herr_t {
    auto& text = *static_cast<std::string*>(data);
    if (text.empty() && error->desc != nullptr) text = error->desc;
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost, &reason);
  const std::string os_marker = "error message = '";
  const size_t start = reason.find(os_marker);
  if (start != std::string::npos) {
    reason = reason.substr(start + os_marker.size());
    reason = reason.substr(0, reason.find('\''));
  }
  return reason;
}

// throws `message` and libhdf5's reason when an HDF5 call reports failure (a negative result)
template <typename T>
T Check(T result, const std::string& message) {
  if (result >= 0) return result;
  const std::string reason = Hdf5Reason();
  throw Error(message + (reason.empty() ? "" : " (" + reason + ")"));
}

H5Id Own(hid_t id, H5Id::CloseFn close, const std::string& message) {
  return H5Id(Check(id, message), close);
}

// a creation property list that records no object times, so equal input gives equal bytes
H5Id UntimedCreationList(hid_t list_class) {
  H5Id list = Own(H5Pcreate(list_class), H5Pclose, "HDF5: cannot create a property list");
  Check(H5Pset_obj_track_times(list.get(), false), "HDF5: cannot set object time tracking");
  return list;
}

// Bob Jenkins' lookup3 hashlittle, as libhdf5 checksums its metadata (H5_checksum_lookup3)
uint32_t Lookup3(const uint8_t* data, size_t length) {
  const auto rotate = [](uint32_t x, int k) { return (x << k) | (x >> (32 - k)); };
  const auto word = [](const uint8_t* p) {
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
  };
  uint32_t a = 0xdeadbeef + static_cast<uint32_t>(length);
  uint32_t b = a;
  uint32_t c = a;
  for (; length > 12; length -= 12, data += 12) {
    a += word(data);
    b += word(data + 4);
    c += word(data + 8);
    a -= c, a ^= rotate(c, 4), c += b;
    b -= a, b ^= rotate(a, 6), a += c;
    c -= b, c ^= rotate(b, 8), b += a;
    a -= c, a ^= rotate(c, 16), c += b;
    b -= a, b ^= rotate(a, 19), a += c;
    c -= b, c ^= rotate(b, 4), b += a;
  }
  if (length == 0) return c;
  uint8_t tail[12] = {};
  std::copy(data, data + length, tail);
  a += word(tail);
  b += word(tail + 4);
  c += word(tail + 8);
  c ^= b, c -= rotate(b, 14);
  a ^= c, a -= rotate(c, 11);
  b ^= a, b -= rotate(a, 25);
  c ^= b, c -= rotate(b, 16);
  a ^= c, a -= rotate(c, 4);
  b ^= a, b -= rotate(a, 14);
  c ^= b, c -= rotate(b, 24);
  return c;
}

// libhdf5 1.10's H5Fget_file_image clears a version-3 superblock's status flags ("open for
// writing") in the copy but keeps the checksum of the flagged superblock, so the copy fails to
// open; recompute the checksum (a no-op where libhdf5 got it right)
void RepairSuperblockChecksum(std::string& bytes) {
  constexpr size_t kVersionAt = 8;
  constexpr size_t kOffsetSizeAt = 9;
  if (bytes.size() < 12 || bytes[kVersionAt] != 3) return;
  const size_t checksum_at = 12 + 4 * static_cast<uint8_t>(bytes[kOffsetSizeAt]);
  if (bytes.size() < checksum_at + 4) return;
  const uint32_t checksum = Lookup3(reinterpret_cast<const uint8_t*>(bytes.data()), checksum_at);
  for (int i = 0; i < 4; ++i) bytes[checksum_at + i] = static_cast<char>(checksum >> (8 * i));
}

// a file access list for the core driver without backing store: the file lives in memory only
H5Id InMemoryAccessList() {
  H5Id list = Own(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "HDF5: cannot create a property list");
  Check(H5Pset_fapl_core(list.get(), kImageIncrement, false),
        "HDF5: cannot select the in-memory driver");
  return list;
}

// numpy's bool as h5py stores it
H5Id BoolType() {
  H5Id type = Own(H5Tenum_create(H5T_NATIVE_INT8), H5Tclose, "HDF5: cannot create bool type");
  const int8_t false_value = 0;
  const int8_t true_value = 1;
  Check(H5Tenum_insert(type.get(), "FALSE", &false_value), "HDF5: cannot build bool type");
  Check(H5Tenum_insert(type.get(), "TRUE", &true_value), "HDF5: cannot build bool type");
  return type;
}

void WriteArray(hid_t parent, const std::string& name, hid_t file_type, hid_t memory_type,
                const void* data, const std::vector<hsize_t>& shape, const std::string& where) {
  const std::string what = where + name;
  const int rank = static_cast<int>(shape.size());
  // unlimited rows, one chunk holding the whole episode (chunk sizes must be positive)
  std::vector<hsize_t> max_shape = shape;
  max_shape[0] = H5S_UNLIMITED;
  std::vector<hsize_t> chunk = shape;
  for (hsize_t& extent : chunk) extent = std::max<hsize_t>(extent, 1);
  H5Id space = Own(H5Screate_simple(rank, shape.data(), max_shape.data()), H5Sclose,
                   what + ": cannot create dataspace " + ShapeString(shape));
  H5Id create_list = UntimedCreationList(H5P_DATASET_CREATE);
  Check(H5Pset_chunk(create_list.get(), rank, chunk.data()), what + ": cannot set chunking");
  H5Id dataset = Own(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT,
                                create_list.get(), H5P_DEFAULT),
                     H5Dclose, what + ": cannot create dataset");
  Check(H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
        what + ": write failed");
}

// a dataset's declared shape must be backed by what the file stores (unwritten chunks would read
// as fill values: a few KB could declare gigabytes), and its values, read as doubles, must fit the
// memory this process may still take
void CheckDeclaredSize(hid_t dataset, hid_t create_list, hid_t type,
                       const std::vector<hsize_t>& shape, const std::string& what) {
  double values = 1;
  for (hsize_t extent : shape) values *= static_cast<double>(extent);
  const double declared = values * static_cast<double>(H5Tget_size(type));
  const double stored = static_cast<double>(H5Dget_storage_size(dataset));
  const bool compressed = H5Pget_nfilters(create_list) > 0;
  if (!compressed && stored < declared) {
    throw Error(what + ": declares " + ShapeString(shape) + " values (" + ShownBytes(declared) +
                ") but stores " + ShownBytes(stored) + "; expected every value written");
  }
  // the machine's limits are read (several /proc files) only for arrays that could matter
  constexpr double kSmall = 64e6;
  if (values * sizeof(double) <= kSmall) return;
  const AvailableMemory available = MemoryAvailable();
  if (values * sizeof(double) > available.bytes) {
    throw Error(what + ": " + ShapeString(shape) + " values need " +
                ShownBytes(values * sizeof(double)) + " of memory, and " +
                ShownBytes(available.bytes) + " is available (" + available.limit + ")");
  }
}

// opens dataset `name`, checking that it exists, has type class `type_class` and shape `shape`
H5Id OpenArray(hid_t parent, const std::string& name, H5T_class_t type_class,
               const std::string& type_name, const std::vector<hsize_t>& shape,
               const std::string& where) {
  const std::string what = where + name;
  if (!HasLink(parent, name, where)) throw Error(what + ": missing field");
  H5Id dataset = Own(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose,
                     what + ": not a readable dataset (corrupt file?)");
  // its values must lie in this file: no external raw-data files, no virtual dataset's sources
  H5Id create_list = Own(H5Dget_create_plist(dataset.get()), H5Pclose, what + ": unreadable");
  const int outside_files = Check(H5Pget_external_count(create_list.get()), what + ": unreadable");
  if (outside_files > 0 || H5Pget_layout(create_list.get()) == H5D_VIRTUAL) {
    throw Error(what + ": its values are stored in other files; expected them in this file");
  }
  H5Id type = Own(H5Dget_type(dataset.get()), H5Tclose, what + ": unreadable dtype");
  if (H5Tget_class(type.get()) != type_class) throw Error(what + ": expected dtype " + type_name);
  H5Id space = Own(H5Dget_space(dataset.get()), H5Sclose, what + ": unreadable shape");
  const int rank = Check(H5Sget_simple_extent_ndims(space.get()), what + ": unreadable shape");
  std::vector<hsize_t> actual(rank);
  Check(H5Sget_simple_extent_dims(space.get(), actual.data(), nullptr),
        what + ": unreadable shape");
  if (actual != shape) {
    throw Error(what + ": expected shape " + ShapeString(shape) + ", got " + ShapeString(actual));
  }
  CheckDeclaredSize(dataset.get(), create_list.get(), type.get(), shape, what);
  return dataset;
}

void WriteScalarAttr(hid_t object, const std::string& name, hid_t file_type, hid_t memory_type,
                     const void* value, const std::string& where) {
  const std::string what = where + "attribute '" + name + "'";
  H5Id space = Own(H5Screate(H5S_SCALAR), H5Sclose, what + ": cannot create dataspace");
  H5Id attr =
      Own(H5Acreate2(object, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
          H5Aclose, what + ": cannot create");
  Check(H5Awrite(attr.get(), memory_type, value), what + ": write failed");
}

// reads a one-element integer attribute, converting it to `memory_type`
void ReadScalarAttr(hid_t object, const std::string& name, hid_t memory_type, void* value,
                    const std::string& where) {
  const std::string what = where + "attribute '" + name + "'";
  if (Check(H5Aexists(object, name.c_str()), what + ": unreadable") == 0) {
    throw Error(what + ": missing");
  }
  H5Id attr = Own(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, what + ": unreadable");
  H5Id type = Own(H5Aget_type(attr.get()), H5Tclose, what + ": unreadable dtype");
  H5Id space = Own(H5Aget_space(attr.get()), H5Sclose, what + ": unreadable shape");
  if (H5Tget_class(type.get()) != H5T_INTEGER || H5Sget_simple_extent_npoints(space.get()) != 1) {
    throw Error(what + ": expected one integer");
  }
  Check(H5Aread(attr.get(), memory_type, value), what + ": read failed");
}

}  // namespace

H5Id::H5Id(H5Id&& other) noexcept
    : id_(std::exchange(other.id_, H5I_INVALID_HID)), close_(other.close_) {}

H5Id& H5Id::operator=(H5Id&& other) noexcept {
  if (this != &other) {
    if (id_ >= 0 && close_ != nullptr) close_(id_);
    id_ = std::exchange(other.id_, H5I_INVALID_HID);
    close_ = other.close_;
  }
  return *this;
}

H5Id::~H5Id() {
  if (id_ >= 0 && close_ != nullptr) close_(id_);
}

void H5Id::Close(const std::string& what) {
  if (id_ < 0 || close_ == nullptr) return;
  Check(close_(std::exchange(id_, H5I_INVALID_HID)), what + ": close failed");
}

void SilenceHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

H5Id CreateHdf5Image(Hdf5Format format) {
  SilenceHdf5Errors();
  H5Id access_list = InMemoryAccessList();
  if (format == Hdf5Format::kChecksummed) {
    Check(H5Pset_libver_bounds(access_list.get(), H5F_LIBVER_V110, H5F_LIBVER_V110),
          "HDF5: cannot set the file format version");
  }
  H5Id create_list = UntimedCreationList(H5P_FILE_CREATE);
  return Own(H5Fcreate(kImageName, H5F_ACC_EXCL, create_list.get(), access_list.get()), H5Fclose,
             "HDF5: cannot create an in-memory file");
}

std::string Hdf5ImageBytes(hid_t file, const std::string& where) {
  Check(H5Fflush(file, H5F_SCOPE_GLOBAL), where + ": cannot flush the HDF5 file");
  const ssize_t size = Check(H5Fget_file_image(file, nullptr, 0), where + ": no file image");
  std::string bytes(static_cast<size_t>(size), '\0');
  Check(H5Fget_file_image(file, bytes.data(), bytes.size()), where + ": no file image");
  RepairSuperblockChecksum(bytes);
  return bytes;
}

H5Id OpenHdf5Image(const std::string& bytes, const std::string& where) {
  SilenceHdf5Errors();
  const std::string what = where + ": not a readable HDF5 file (corrupt or truncated)";
  if (bytes.empty()) throw Error(what + ": empty file");
  H5Id access_list = InMemoryAccessList();
  Check(H5Pset_file_image(access_list.get(), const_cast<char*>(bytes.data()), bytes.size()),
        "HDF5: cannot hand over the file image");
  return Own(H5Fopen(kImageName, H5F_ACC_RDONLY, access_list.get()), H5Fclose, what);
}

H5Id CreateGroup(hid_t parent, const std::string& name, const std::string& where) {
  H5Id create_list = UntimedCreationList(H5P_GROUP_CREATE);
  return Own(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, create_list.get(), H5P_DEFAULT),
             H5Gclose, where + name + ": cannot create group");
}

H5Id OpenGroup(hid_t parent, const std::string& name, const std::string& where) {
  if (!HasLink(parent, name, where)) throw Error(where + name + ": missing group");
  return Own(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), H5Gclose,
             where + name + ": not a readable group (corrupt file?)");
}

bool HasLink(hid_t parent, const std::string& name, const std::string& where) {
  if (H5Lexists(parent, name.c_str(), H5P_DEFAULT) <= 0) return false;
  H5L_info_t info;  // HDF5 1.10 (Debian bookworm's)
  Check(H5Lget_info(parent, name.c_str(), &info, H5P_DEFAULT), where + name + ": unreadable link");
  if (info.type == H5L_TYPE_HARD) return true;
  const std::string kind = info.type == H5L_TYPE_EXTERNAL ? "an external link"
                           : info.type == H5L_TYPE_SOFT   ? "a soft link"
                                                          : "a user-defined link";
  throw Error(where + name + ": " + kind + "; expected a group or dataset of this file");
}

hsize_t CountLinks(hid_t group, const std::string& where) {
  H5G_info_t info;
  Check(H5Gget_info(group, &info), where + ": unreadable group");
  return info.nlinks;
}

void WriteDoubles(hid_t parent, const std::string& name, const std::vector<double>& values,
                  const std::vector<hsize_t>& shape, const std::string& where) {
  WriteArray(parent, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.data(), shape, where);
}

void WriteBools(hid_t parent, const std::string& name, const std::vector<uint8_t>& values,
                const std::string& where) {
  const std::vector<int8_t> bytes(values.begin(), values.end());
  H5Id type = BoolType();
  WriteArray(parent, name, type.get(), type.get(), bytes.data(), {bytes.size()}, where);
}

std::vector<double> ReadDoubles(hid_t parent, const std::string& name,
                                const std::vector<hsize_t>& shape, const std::string& where) {
  H5Id dataset = OpenArray(parent, name, H5T_FLOAT, "float", shape, where);
  hsize_t count = 1;
  for (hsize_t extent : shape) count *= extent;
  std::vector<double> values(count);
  Check(H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
        where + name + ": read failed (corrupt data)");
  return values;
}

std::vector<uint8_t> ReadBools(hid_t parent, const std::string& name, hsize_t length,
                               const std::string& where) {
  H5Id dataset = OpenArray(parent, name, H5T_ENUM, "bool", {length}, where);
  H5Id type = BoolType();
  std::vector<int8_t> bytes(length);
  Check(H5Dread(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()),
        where + name + ": read failed (expected bool values FALSE/TRUE)");
  return std::vector<uint8_t>(bytes.begin(), bytes.end());
}

void WriteInt64Attr(hid_t object, const std::string& name, int64_t value,
                    const std::string& where) {
  WriteScalarAttr(object, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value, where);
}

void WriteUint64Attr(hid_t object, const std::string& name, uint64_t value,
                     const std::string& where) {
  WriteScalarAttr(object, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, &value, where);
}

int64_t ReadInt64Attr(hid_t object, const std::string& name, const std::string& where) {
  int64_t value = 0;
  ReadScalarAttr(object, name, H5T_NATIVE_INT64, &value, where);
  return value;
}

uint64_t ReadUint64Attr(hid_t object, const std::string& name, uint64_t fallback,
                        const std::string& where) {
  if (H5Aexists(object, name.c_str()) <= 0) return fallback;
  uint64_t value = 0;
  ReadScalarAttr(object, name, H5T_NATIVE_UINT64, &value, where);
  return value;
}

std::string ShapeString(const std::vector<hsize_t>& shape) {
  std::string text = "[";
  for (size_t i = 0; i < shape.size(); ++i) {
    text += (i > 0 ? ", " : "") + std::to_string(shape[i]);
  }
  return text + "]";
}

}  // namespace cfgail::data
