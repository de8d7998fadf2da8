// Internal to data: RAII owners for HDF5 ids, HDF5 files as bytes in memory (libhdf5 never
// touches the disk: cfgail's own checked writes and reads do), and the few array and attribute
// operations the Minari layout needs. Every failure throws cfgail::Error prefixed by `where` (the
// file and the group path, e.g. "d/data/main_data.hdf5: episode_3/observations/") and followed by
// libhdf5's innermost reason; HDF5's own error printing is switched off.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace cfgail::data {

// Owns one HDF5 id and closes it with the matching H5Xclose: checked by Close, silently by the
// destructor (which never throws), never twice.
class H5Id {
 public:
  using CloseFn = herr_t (*)(hid_t);
  H5Id() = default;
  H5Id(hid_t id, CloseFn close) : id_(id), close_(close) {}
  H5Id(const H5Id&) = delete;
  H5Id& operator=(const H5Id&) = delete;
  H5Id(H5Id&& other) noexcept;
  H5Id& operator=(H5Id&& other) noexcept;
  ~H5Id();

  hid_t get() const { return id_; }
  // Closes the id now; throws Error "<what>: close failed (<reason>)" when libhdf5 fails to.
  void Close(const std::string& what);

 private:
  hid_t id_ = H5I_INVALID_HID;
  CloseFn close_ = nullptr;
};

// Turns off HDF5's printing of its error stack; our errors carry the message instead.
void SilenceHdf5Errors();

// The file formats. kChecksummed is what cfgail writes: library-version bounds 1.10 (the earliest
// in which every piece of file metadata, chunk indexes included, carries a checksum that libhdf5
// verifies when reading; HDF5 >= 1.10 and so h5py read it). kEarliest is h5py's default and so
// that of most third-party files: no metadata checksums.
enum class Hdf5Format { kChecksummed, kEarliest };

// A new, empty HDF5 file in memory (core driver, no backing store).
H5Id CreateHdf5Image(Hdf5Format format);
// The bytes of the in-memory file `file`, flushed first; `where` names it in errors.
std::string Hdf5ImageBytes(hid_t file, const std::string& where);
// Opens `bytes` (a whole HDF5 file) read-only from memory; errors name `where`.
H5Id OpenHdf5Image(const std::string& bytes, const std::string& where);

// groups; errors name `where` followed by the group's name
H5Id CreateGroup(hid_t parent, const std::string& name, const std::string& where);
// Opens group `name`; throws "<where><name>: missing group" when there is none.
H5Id OpenGroup(hid_t parent, const std::string& name, const std::string& where);
// Whether `parent` holds `name` as an object of this file (a hard link); throws "<where><name>:
// an external/soft link; expected a group or dataset of this file" for any other kind of link,
// since following one would read (or block on) whatever it names outside the checked bytes.
bool HasLink(hid_t parent, const std::string& name, const std::string& where);
// Number of links (groups and datasets) directly under `group`.
hsize_t CountLinks(hid_t group, const std::string& where);

// arrays: `shape` is [rows] or [rows, cols]; chunked with an unlimited first dimension (Minari).
void WriteDoubles(hid_t parent, const std::string& name, const std::vector<double>& values,
                  const std::vector<hsize_t>& shape, const std::string& where);
// bool as h5py writes it: an int8 enum {FALSE = 0, TRUE = 1}.
void WriteBools(hid_t parent, const std::string& name, const std::vector<uint8_t>& values,
                const std::string& where);
// Reads a floating-point dataset (float32 or float64) of exactly `shape` as doubles.
std::vector<double> ReadDoubles(hid_t parent, const std::string& name,
                                const std::vector<hsize_t>& shape, const std::string& where);
// Reads a bool (enum) dataset of exactly [length] as 0/1.
std::vector<uint8_t> ReadBools(hid_t parent, const std::string& name, hsize_t length,
                               const std::string& where);

// scalar integer attributes (h5py writes Python ints as int64)
void WriteInt64Attr(hid_t object, const std::string& name, int64_t value, const std::string& where);
void WriteUint64Attr(hid_t object, const std::string& name, uint64_t value,
                     const std::string& where);
int64_t ReadInt64Attr(hid_t object, const std::string& name, const std::string& where);
// The attribute as uint64, or `fallback` when the object has no attribute `name`.
uint64_t ReadUint64Attr(hid_t object, const std::string& name, uint64_t fallback,
                        const std::string& where);

// "[51, 25]"
std::string ShapeString(const std::vector<hsize_t>& shape);

}  // namespace cfgail::data
