// Thin RAII layer over the HDF5 1.10 C API, used by the result file writer and reader.
//
// - handle<K>: owning, move-only hid_t that closes itself with the close call of its kind.
// - Every HDF5 call is checked; failures throw relmc::h5::error naming the HDF5 call, the object and the message
//   of the innermost entry of the HDF5 error stack. HDF5's automatic error printing to stderr is switched off
//   (per thread) by every entry point of this layer.
// - Helpers produce only what h5py, pandas and MATLAB read: variable-length UTF-8 string attributes, fixed-length
//   strings in datasets and compound members (Octave's load stops at variable-length or UTF-8 string datasets),
//   little-endian IEEE / two's-complement numbers, packed compound types without variable-length members, chunked
//   datasets with shuffle + gzip, dimension scales (H5DS). Files use the default (earliest) format, readable by
//   HDF5 1.8 and later.
// - Files are opened with a metadata cache that never evicts dirty entries (metadata reach the file only when it
//   is flushed) and through a journaling driver that makes every flush an atomic checkpoint (hdf5_journal.hpp):
//   a process killed at any moment, inside a flush too, leaves the last flushed state readable (raw data written
//   after it are ignored).
#pragma once

#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace relmc::h5 {

// An HDF5 call failed.
class error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

enum class kind { file, group, dataset, dataspace, datatype, attribute, plist, object };

// Owning HDF5 identifier.
template <kind K> class handle {
  public:
    handle() noexcept = default;
    explicit handle(hid_t id) noexcept : id_(id) {}
    handle(const handle&) = delete;
    handle& operator=(const handle&) = delete;
    handle(handle&& o) noexcept : id_(o.release()) {}
    handle& operator=(handle&& o) noexcept
    {
        if (this != &o) {
            reset();
            id_ = o.release();
        }
        return *this;
    }
    ~handle() { reset(); }

    [[nodiscard]] hid_t id() const noexcept { return id_; }
    [[nodiscard]] bool valid() const noexcept { return id_ >= 0; }
    hid_t release() noexcept
    {
        const hid_t i = id_;
        id_ = H5I_INVALID_HID;
        return i;
    }
    void reset() noexcept; // closes; errors on close are ignored (nothing sensible to do in a destructor)

  private:
    hid_t id_ = H5I_INVALID_HID;
};

using file = handle<kind::file>;
using group = handle<kind::group>;
using dataset = handle<kind::dataset>;
using dataspace = handle<kind::dataspace>;
using datatype = handle<kind::datatype>;
using attribute = handle<kind::attribute>;
using plist = handle<kind::plist>;
using object = handle<kind::object>;

// Switch off HDF5's automatic error printing for the calling thread (idempotent, cheap).
void quiet_errors() noexcept;

// Throw h5::error if `status` < 0 ("HDF5 <call> failed for '<what>': <HDF5 message>"). Returns status.
hid_t check(hid_t status, std::string_view call, std::string_view what);

// --- files -------------------------------------------------------------------------------------------------
// Create a file. If it exists: overwrite when `overwrite`, else throw h5::error saying so.
[[nodiscard]] file create_file(const std::filesystem::path& path, bool overwrite);
[[nodiscard]] file open_file(const std::filesystem::path& path, bool read_write);
// Read-only, without HDF5's file lock: a file another process is writing (relmc info on a running run). What is
// read is the writer's last flushed state; a read racing a flush may fail and can be retried.
[[nodiscard]] file open_file_unlocked(const std::filesystem::path& path);
// Flush all buffers of the file to disk (H5Fflush, global scope).
void flush(const file& f);
// The POSIX file descriptor under an open file (the default sec2 driver), or -1 for another driver.
[[nodiscard]] int posix_descriptor(const file& f) noexcept;
// Close the file now and report a failure (the handle is released either way).
void close(file& f);
// Close every HDF5 object still open in the process (the exit path after a failure, so that the library's
// atexit handler has nothing left to flush). Returns the number closed.
std::size_t close_all_files() noexcept;

// --- groups and links ----------------------------------------------------------------------------------------
// True if every component of the '/'-separated path exists below loc.
[[nodiscard]] bool exists(hid_t loc, std::string_view path);
// Create a group, with the intermediate groups.
[[nodiscard]] group create_group(hid_t loc, std::string_view path);
[[nodiscard]] group open_group(hid_t loc, std::string_view path);
[[nodiscard]] dataset open_dataset(hid_t loc, std::string_view path);
// Remove a link if it exists (the space is not reclaimed in the file).
void unlink_if_exists(hid_t loc, std::string_view path);
// Names of the links directly in a group, in name order.
[[nodiscard]] std::vector<std::string> list_links(hid_t group_id);

// --- types ---------------------------------------------------------------------------------------------------
// Copy of a predefined type (e.g. H5T_IEEE_F64LE), owned.
[[nodiscard]] datatype copy_type(hid_t predefined);
// Fixed-length, NUL-terminated UTF-8 string type of `size` bytes (terminator included; size >= 1).
[[nodiscard]] datatype string_type(std::size_t size);

// Builds a compound memory type (with the struct's layout) and the matching packed file type.
class compound_builder {
  public:
    explicit compound_builder(std::size_t struct_size);
    // A member at byte `offset` of the struct: memory type `mem_type`, stored in the file as `file_type`.
    compound_builder& add(const std::string& name, std::size_t offset, hid_t mem_type, hid_t file_type);
    [[nodiscard]] datatype memory_type() const;
    [[nodiscard]] datatype file_type() const;
    [[nodiscard]] const std::vector<std::string>& names() const noexcept { return names_; }

  private:
    struct member {
        std::string name;
        std::size_t offset;
        hid_t mem; // borrowed predefined or owned (kept alive in owned_)
        hid_t file;
    };
    std::size_t size_;
    std::vector<member> members_;
    std::vector<std::string> names_;
    std::vector<datatype> owned_;
};

// --- attributes ----------------------------------------------------------------------------------------------
// Create or overwrite an attribute of object `obj` (overwritten in place when type and shape agree).
// String attributes are variable-length UTF-8 (h5py: str, so attrs["units"] == "m" holds; MATLAB: char / cellstr).
void write_attribute(hid_t obj, const std::string& name, std::string_view value); // scalar string
void write_attribute_f64(hid_t obj, const std::string& name, double value);
void write_attribute_i64(hid_t obj, const std::string& name, std::int64_t value);
void write_attribute_u64(hid_t obj, const std::string& name, std::uint64_t value);
void write_attribute_strings(hid_t obj, const std::string& name, std::span<const std::string> values);
void write_attribute_f64s(hid_t obj, const std::string& name, std::span<const double> values);

[[nodiscard]] bool has_attribute(hid_t obj, const std::string& name);
[[nodiscard]] std::string read_attribute_string(hid_t obj, const std::string& name);
[[nodiscard]] std::vector<std::string> read_attribute_strings(hid_t obj, const std::string& name);
[[nodiscard]] double read_attribute_f64(hid_t obj, const std::string& name);
[[nodiscard]] std::vector<double> read_attribute_f64s(hid_t obj, const std::string& name); // any length, also 0
[[nodiscard]] std::int64_t read_attribute_i64(hid_t obj, const std::string& name);
[[nodiscard]] std::uint64_t read_attribute_u64(hid_t obj, const std::string& name);

// --- datasets ------------------------------------------------------------------------------------------------
struct dataset_options {
    std::vector<hsize_t> chunk;        //!< [-] chunk dims; empty: contiguous (no filters possible)
    int gzip_level = 4;                //!< [-] 0: no deflate; 1..9
    bool shuffle = true;               //!< [-] byte shuffle before deflate
    const void* fill_value = nullptr;  //!< fill value in the FILE type's memory representation, or null
    hid_t fill_type = H5I_INVALID_HID; //!< memory type of fill_value (defaults to the file type)
    bool allocate_early = false;       //!< allocate (and fill) all storage at creation (H5D_ALLOC_TIME_EARLY)
};

// Create a dataset of `dims`; `maxdims` empty means fixed size; H5S_UNLIMITED entries make it extendible.
[[nodiscard]] dataset create_dataset(hid_t loc, const std::string& name, hid_t file_type, std::span<const hsize_t> dims,
                                     std::span<const hsize_t> maxdims, const dataset_options& options);
// Scalar dataset (contiguous).
[[nodiscard]] dataset create_scalar_dataset(hid_t loc, const std::string& name, hid_t file_type);
// Scalar fixed-length string dataset holding `text` (character set ASCII when every byte is, else UTF-8).
void write_string_dataset(hid_t loc, const std::string& name, std::string_view text);
[[nodiscard]] std::string read_string_dataset(hid_t loc, const std::string& name);

[[nodiscard]] std::vector<hsize_t> dims(hid_t ds);
// Grow dimension 0 to at least n0 (other dims unchanged).
void ensure_extent0(hid_t ds, hsize_t n0);
// Set the full extent (may shrink).
void set_extent(hid_t ds, std::span<const hsize_t> new_dims);
// Write the block at `offset` of size `count` from memory of type mem_type.
// Store one chunk's bytes as they are, already filtered by the dataset's whole pipeline (H5Dwrite_chunk, filter
// mask 0), at chunk offset `offset` (element coordinates of the chunk's first element).
void write_raw_chunk(hid_t ds, std::span<const hsize_t> offset, std::span<const unsigned char> bytes);
void write_block(hid_t ds, hid_t mem_type, std::span<const hsize_t> offset, std::span<const hsize_t> count,
                 const void* data);
void read_block(hid_t ds, hid_t mem_type, std::span<const hsize_t> offset, std::span<const hsize_t> count, void* data);
// Whole dataset.
void write_all(hid_t ds, hid_t mem_type, const void* data);
void read_all(hid_t ds, hid_t mem_type, void* data);
// Total number of elements.
[[nodiscard]] hsize_t element_count(hid_t ds);
// The dataset's stored bytes, read with its own file type (no conversion).
[[nodiscard]] std::vector<unsigned char> read_raw(hid_t ds);

// Read every element of the dataset back (chunk row by chunk row), which checks each chunk's Fletcher32
// checksum and decompression. Throws h5::error.
void verify_dataset(hid_t ds);
// verify_dataset for every dataset below loc whose path does not start with skip_prefix; the error names the
// first damaged dataset ("dataset /x/y is damaged: ...").
void verify_datasets(hid_t loc, std::string_view skip_prefix = {});

// --- dimension scales ----------------------------------------------------------------------------------------
void make_dimension_scale(hid_t ds, const std::string& name);
// Attaches scale to dimension dim of ds (H5DS: ds's DIMENSION_LIST names the scale, which h5py's .dims and HDFView
// read) and then removes the scale's REFERENCE_LIST, H5DS's back-pointers from the scale to the datasets: PyTables
// 3.7 cannot parse an attribute of object references inside a compound and fails on the whole file (print(file),
// walk_nodes(), KeyError 'Reference'), and under the earliest file format the list's 64 KiB attribute limit caps a
// scale at ~4000 datasets. H5DSis_attached is then false; nothing in relmc or the readers we test needs it
// (docs/hdf5-schema.md, "Other tools"; tests/py/check_pytables.py).
void attach_dimension_scale(hid_t ds, hid_t scale, unsigned dim);

// --- introspection -------------------------------------------------------------------------------------------
struct object_description {
    std::string path; //!< absolute path
    bool is_group = false;
    std::vector<hsize_t> dims; //!< empty for scalars and groups
    std::string type;          //!< "float64", "uint64", "int32", "string[32]", "compound{a,b,...}", ...
    std::string units;         //!< the `units` attribute (array entries joined by ", "), or empty
};
// Every group and dataset below `loc` (depth first, names in order), hard links only.
[[nodiscard]] std::vector<object_description> describe_objects(hid_t loc);
[[nodiscard]] std::string describe_type(hid_t type);

} // namespace relmc::h5
