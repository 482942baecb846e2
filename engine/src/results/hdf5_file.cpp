// RAII layer over the HDF5 C API; see hdf5_file.hpp.
#include "relmc/engine/results/hdf5_file.hpp"

#include "results/hdf5_journal.hpp"

#include <hdf5_hl.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <system_error>

namespace relmc::h5 {

namespace {

struct error_text {
    std::string innermost;
    std::string outermost;
};

herr_t walk_cb(unsigned n, const H5E_error2_t* e, void* data)
{
    auto* t = static_cast<error_text*>(data);
    std::string s = std::string(e->func_name ? e->func_name : "?") + ": " + (e->desc ? e->desc : "");
    if (n == 0) t->outermost = s;
    t->innermost = std::move(s);
    return 0;
}

std::string hdf5_message()
{
    error_text t;
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, walk_cb, &t);
    H5Eclear2(H5E_DEFAULT);
    if (t.innermost.empty()) return "no HDF5 error message";
    if (t.innermost == t.outermost) return t.innermost;
    return t.outermost + " (" + t.innermost + ")";
}

template <kind K> herr_t close_id(hid_t id) noexcept
{
    if constexpr (K == kind::file) return H5Fclose(id);
    if constexpr (K == kind::group) return H5Gclose(id);
    if constexpr (K == kind::dataset) return H5Dclose(id);
    if constexpr (K == kind::dataspace) return H5Sclose(id);
    if constexpr (K == kind::datatype) return H5Tclose(id);
    if constexpr (K == kind::attribute) return H5Aclose(id);
    if constexpr (K == kind::plist) return H5Pclose(id);
    if constexpr (K == kind::object) return H5Oclose(id);
    return -1;
}

std::vector<std::string> split_path(std::string_view path)
{
    std::vector<std::string> parts;
    std::size_t i = 0;
    while (i < path.size()) {
        const std::size_t j = path.find('/', i);
        const std::size_t e = j == std::string_view::npos ? path.size() : j;
        if (e > i) parts.emplace_back(path.substr(i, e - i));
        i = e + 1;
    }
    return parts;
}

plist file_access_plist()
{
    plist fapl(check(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate", "file access property list"));
    // Metadata cache without evictions: dirty metadata reach the disk only at H5Fflush / H5Fclose, so the file on
    // disk always holds the last flushed consistent state. The cache grows as needed (result files have little
    // metadata).
    H5AC_cache_config_t cfg{};
    cfg.version = H5AC__CURR_CACHE_CONFIG_VERSION;
    check(H5Pget_mdc_config(fapl.id(), &cfg), "H5Pget_mdc_config", "file access property list");
    cfg.evictions_enabled = false;
    cfg.incr_mode = H5C_incr__off;
    cfg.flash_incr_mode = H5C_flash_incr__off;
    cfg.decr_mode = H5C_decr__off;
    cfg.set_initial_size = true;
    cfg.initial_size = std::size_t{8} << 20;
    cfg.max_size = std::max(cfg.max_size, cfg.initial_size);
    cfg.min_size = std::min(cfg.min_size, cfg.initial_size);
    check(H5Pset_mdc_config(fapl.id(), &cfg), "H5Pset_mdc_config", "file access property list");
    // Every flush an atomic checkpoint, whatever kills the process (hdf5_journal.hpp).
    use_journal_driver(fapl.id());
    return fapl;
}

dataspace simple_space(std::span<const hsize_t> d, std::span<const hsize_t> maxd = {})
{
    if (d.empty()) return dataspace(check(H5Screate(H5S_SCALAR), "H5Screate", "scalar dataspace"));
    return dataspace(check(H5Screate_simple(static_cast<int>(d.size()), d.data(), maxd.empty() ? nullptr : maxd.data()),
                           "H5Screate_simple", "dataspace"));
}

// Transfer property list whose type-conversion buffer fits the request. HDF5's default is a 1 MiB conversion and
// a 1 MiB zeroed background buffer per H5Dread/H5Dwrite of a compound, which dominated the cost of appending small
// chunks (page faults and memset of 2 MiB per call).
plist transfer_plist(hid_t ds, hid_t mem_type, hsize_t n_elements)
{
    plist dxpl(check(H5Pcreate(H5P_DATASET_XFER), "H5Pcreate", "transfer property list"));
    const hid_t ft = H5Dget_type(ds);
    std::size_t size = H5Tget_size(mem_type);
    if (ft >= 0) {
        size = std::max(size, H5Tget_size(ft));
        H5Tclose(ft);
    }
    const auto bytes = static_cast<std::size_t>(
        std::clamp<hsize_t>(n_elements * size, std::max<std::size_t>(size, 4096), hsize_t{64} << 20));
    check(H5Pset_buffer(dxpl.id(), bytes, nullptr, nullptr), "H5Pset_buffer", "transfer property list");
    return dxpl;
}

std::string object_name(hid_t id)
{
    const ssize_t n = H5Iget_name(id, nullptr, 0);
    if (n <= 0) return "?";
    std::string s(static_cast<std::size_t>(n), '\0');
    H5Iget_name(id, s.data(), s.size() + 1);
    return s;
}

attribute create_or_open_attribute(hid_t obj, const std::string& name, hid_t type, hid_t space)
{
    const std::string what = object_name(obj) + "@" + name;
    const htri_t ex = H5Aexists(obj, name.c_str());
    check(ex, "H5Aexists", what);
    if (ex > 0) {
        attribute a(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "H5Aopen", what));
        datatype t(check(H5Aget_type(a.id()), "H5Aget_type", what));
        dataspace s(check(H5Aget_space(a.id()), "H5Aget_space", what));
        const htri_t same_type = H5Tequal(t.id(), type);
        const htri_t same_space = H5Sextent_equal(s.id(), space);
        if (same_type > 0 && same_space > 0) return a;
        a.reset();
        check(H5Adelete(obj, name.c_str()), "H5Adelete", what);
    }
    return attribute(check(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), "H5Acreate2", what));
}

template <class T>
void write_scalar_attribute(hid_t obj, const std::string& name, hid_t file_type, hid_t mem_type, T value)
{
    dataspace s = simple_space({});
    attribute a = create_or_open_attribute(obj, name, file_type, s.id());
    check(H5Awrite(a.id(), mem_type, &value), "H5Awrite", object_name(obj) + "@" + name);
}

template <class T> T read_scalar_attribute(hid_t obj, const std::string& name, hid_t mem_type)
{
    const std::string what = object_name(obj) + "@" + name;
    attribute a(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "H5Aopen", what));
    dataspace s(check(H5Aget_space(a.id()), "H5Aget_space", what));
    if (H5Sget_simple_extent_npoints(s.id()) != 1) throw error("attribute " + what + " is not a scalar");
    T v{};
    check(H5Aread(a.id(), mem_type, &v), "H5Aread", what);
    return v;
}

std::string trim_fixed(const char* p, std::size_t n)
{
    std::size_t len = 0;
    while (len < n && p[len] != '\0') ++len;
    return {p, len};
}

// Read a fixed- or variable-length string attribute/dataset payload of `count` elements.
std::vector<std::string> read_strings(hid_t type, std::size_t count, const std::string& what,
                                      const std::function<herr_t(hid_t, void*)>& reader)
{
    std::vector<std::string> out;
    if (H5Tget_class(type) != H5T_STRING) throw error(what + " is not a string");
    const htri_t vlen = H5Tis_variable_str(type);
    check(vlen, "H5Tis_variable_str", what);
    if (vlen > 0) {
        datatype mt(check(H5Tcopy(H5T_C_S1), "H5Tcopy", what));
        check(H5Tset_size(mt.id(), H5T_VARIABLE), "H5Tset_size", what);
        check(H5Tset_cset(mt.id(), H5Tget_cset(type)), "H5Tset_cset", what);
        std::vector<char*> ptrs(count, nullptr);
        check(reader(mt.id(), ptrs.data()), "read", what);
        for (char* p : ptrs) {
            out.emplace_back(p ? p : "");
            H5free_memory(p);
        }
        return out;
    }
    const std::size_t size = H5Tget_size(type);
    datatype mt(check(H5Tcopy(H5T_C_S1), "H5Tcopy", what));
    check(H5Tset_size(mt.id(), size), "H5Tset_size", what);
    check(H5Tset_strpad(mt.id(), H5Tget_strpad(type)), "H5Tset_strpad", what);
    check(H5Tset_cset(mt.id(), H5Tget_cset(type)), "H5Tset_cset", what);
    std::vector<char> buf(size * count + 1, '\0');
    check(reader(mt.id(), buf.data()), "read", what);
    for (std::size_t i = 0; i < count; ++i) out.push_back(trim_fixed(buf.data() + i * size, size));
    return out;
}

// Variable-length UTF-8 string type (h5py reads it as str, MATLAB as char / cellstr).
datatype vlen_utf8_type()
{
    datatype t(check(H5Tcopy(H5T_C_S1), "H5Tcopy", "string type"));
    check(H5Tset_size(t.id(), H5T_VARIABLE), "H5Tset_size", "string type");
    check(H5Tset_cset(t.id(), H5T_CSET_UTF8), "H5Tset_cset", "string type");
    return t;
}

// A variable-length UTF-8 string attribute: scalar (as_array false, one value) or a 1-D array.
void write_attribute_strings_shaped(hid_t obj, const std::string& name, std::span<const std::string> values,
                                    bool as_array)
{
    quiet_errors();
    const datatype t = vlen_utf8_type();
    const hsize_t n = values.size();
    const dataspace s = as_array ? simple_space(std::span<const hsize_t>(&n, 1)) : simple_space({});
    const attribute a = create_or_open_attribute(obj, name, t.id(), s.id());
    if (values.empty()) return; // an empty array: nothing to write (HDF5 refuses a null buffer)
    std::vector<const char*> ptrs;
    ptrs.reserve(values.size());
    for (const auto& v : values) ptrs.push_back(v.c_str());
    check(H5Awrite(a.id(), t.id(), ptrs.data()), "H5Awrite", object_name(obj) + "@" + name);
}

} // namespace

template <kind K> void handle<K>::reset() noexcept
{
    if (id_ >= 0) {
        quiet_errors();
        (void)close_id<K>(id_);
    }
    id_ = H5I_INVALID_HID;
}

template class handle<kind::file>;
template class handle<kind::group>;
template class handle<kind::dataset>;
template class handle<kind::dataspace>;
template class handle<kind::datatype>;
template class handle<kind::attribute>;
template class handle<kind::plist>;
template class handle<kind::object>;

void quiet_errors() noexcept
{
    thread_local bool done = false;
    if (!done) {
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
        done = true;
    }
}

hid_t check(hid_t status, std::string_view call, std::string_view what)
{
    if (status < 0)
        throw error("HDF5 " + std::string(call) + " failed for '" + std::string(what) + "': " + hdf5_message());
    return status;
}

// --- files ---------------------------------------------------------------------------------------------------

file create_file(const std::filesystem::path& path, bool overwrite)
{
    quiet_errors();
    std::error_code ec;
    if (!overwrite && std::filesystem::exists(path, ec))
        throw error(path.string() + " already exists; it is never overwritten without --force");
    plist fapl = file_access_plist();
    return file(check(H5Fcreate(path.c_str(), overwrite ? H5F_ACC_TRUNC : H5F_ACC_EXCL, H5P_DEFAULT, fapl.id()),
                      "H5Fcreate", path.string()));
}

file open_file(const std::filesystem::path& path, bool read_write)
{
    quiet_errors();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw error(path.string() + ": no such file");
    plist fapl = file_access_plist();
    return file(
        check(H5Fopen(path.c_str(), read_write ? H5F_ACC_RDWR : H5F_ACC_RDONLY, fapl.id()), "H5Fopen", path.string()));
}

file open_file_unlocked(const std::filesystem::path& path)
{
    quiet_errors();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw error(path.string() + ": no such file");
    plist fapl(check(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate", "file access property list"));
    use_journal_driver(fapl.id()); // finishes a checkpoint a killed writer left half-applied (hdf5_journal.hpp)
    check(H5Pset_file_locking(fapl.id(), false, true), "H5Pset_file_locking", path.string());
    return file(check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.id()), "H5Fopen", path.string()));
}

void flush(const file& f)
{
    check(H5Fflush(f.id(), H5F_SCOPE_GLOBAL), "H5Fflush", object_name(f.id()));
}

int posix_descriptor(const file& f) noexcept
{
    quiet_errors();
    const hid_t fapl = H5Fget_access_plist(f.id());
    if (fapl < 0) return -1;
    const hid_t driver = H5Pget_driver(fapl);
    const bool posix = driver == H5FD_SEC2 || driver == journal_driver();
    H5Pclose(fapl);
    void* handle = nullptr;
    if (!posix || H5Fget_vfd_handle(f.id(), H5P_DEFAULT, &handle) < 0 || handle == nullptr) return -1;
    return *static_cast<int*>(handle);
}

void close(file& f)
{
    if (!f.valid()) return;
    quiet_errors();
    const hid_t id = f.release();
    check(H5Fclose(id), "H5Fclose", "file");
}

std::size_t close_all_files() noexcept
{
    quiet_errors();
    const ssize_t n = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
    if (n <= 0) return 0;
    std::vector<hid_t> ids(static_cast<std::size_t>(n));
    const ssize_t got = H5Fget_obj_ids(H5F_OBJ_ALL, H5F_OBJ_ALL, ids.size(), ids.data());
    std::size_t closed = 0;
    for (ssize_t i = 0; i < got; ++i) {
        const hid_t id = ids[static_cast<std::size_t>(i)];
        const H5I_type_t t = H5Iget_type(id);
        herr_t r = -1;
        if (t == H5I_FILE)
            r = H5Fclose(id);
        else if (t == H5I_DATASET)
            r = H5Dclose(id);
        else if (t == H5I_GROUP)
            r = H5Gclose(id);
        else if (t == H5I_DATATYPE)
            r = H5Tclose(id);
        else if (t == H5I_ATTR)
            r = H5Aclose(id);
        closed += r >= 0 ? 1 : 0;
    }
    return closed;
}

// --- groups and links ----------------------------------------------------------------------------------------

bool exists(hid_t loc, std::string_view path)
{
    quiet_errors();
    std::string prefix = !path.empty() && path.front() == '/' ? "/" : "";
    for (const auto& part : split_path(path)) {
        prefix += part;
        const htri_t e = H5Lexists(loc, prefix.c_str(), H5P_DEFAULT);
        check(e, "H5Lexists", prefix);
        if (e == 0) return false;
        prefix += "/";
    }
    return true;
}

group create_group(hid_t loc, std::string_view path)
{
    quiet_errors();
    plist lcpl(check(H5Pcreate(H5P_LINK_CREATE), "H5Pcreate", "link creation property list"));
    check(H5Pset_create_intermediate_group(lcpl.id(), 1), "H5Pset_create_intermediate_group", path);
    const std::string p(path);
    return group(check(H5Gcreate2(loc, p.c_str(), lcpl.id(), H5P_DEFAULT, H5P_DEFAULT), "H5Gcreate2", p));
}

group open_group(hid_t loc, std::string_view path)
{
    quiet_errors();
    const std::string p(path);
    return group(check(H5Gopen2(loc, p.c_str(), H5P_DEFAULT), "H5Gopen2", p));
}

dataset open_dataset(hid_t loc, std::string_view path)
{
    quiet_errors();
    const std::string p(path);
    return dataset(check(H5Dopen2(loc, p.c_str(), H5P_DEFAULT), "H5Dopen2", p));
}

void unlink_if_exists(hid_t loc, std::string_view path)
{
    if (!exists(loc, path)) return;
    const std::string p(path);
    check(H5Ldelete(loc, p.c_str(), H5P_DEFAULT), "H5Ldelete", p);
}

std::vector<std::string> list_links(hid_t group_id)
{
    quiet_errors();
    H5G_info_t info{};
    check(H5Gget_info(group_id, &info), "H5Gget_info", object_name(group_id));
    std::vector<std::string> names;
    for (hsize_t i = 0; i < info.nlinks; ++i) {
        const ssize_t n = H5Lget_name_by_idx(group_id, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
        check(n, "H5Lget_name_by_idx", object_name(group_id));
        std::string s(static_cast<std::size_t>(n), '\0');
        check(H5Lget_name_by_idx(group_id, ".", H5_INDEX_NAME, H5_ITER_INC, i, s.data(), s.size() + 1, H5P_DEFAULT),
              "H5Lget_name_by_idx", object_name(group_id));
        names.push_back(std::move(s));
    }
    return names;
}

// --- types ---------------------------------------------------------------------------------------------------

datatype copy_type(hid_t predefined)
{
    quiet_errors();
    return datatype(check(H5Tcopy(predefined), "H5Tcopy", "predefined type"));
}

datatype string_type(std::size_t size)
{
    quiet_errors();
    datatype t(check(H5Tcopy(H5T_C_S1), "H5Tcopy", "string type"));
    check(H5Tset_size(t.id(), std::max<std::size_t>(size, 1)), "H5Tset_size", "string type");
    check(H5Tset_strpad(t.id(), H5T_STR_NULLTERM), "H5Tset_strpad", "string type");
    check(H5Tset_cset(t.id(), H5T_CSET_UTF8), "H5Tset_cset", "string type");
    return t;
}

compound_builder::compound_builder(std::size_t struct_size) : size_(struct_size) {}

compound_builder& compound_builder::add(const std::string& name, std::size_t offset, hid_t mem_type, hid_t file_type)
{
    quiet_errors();
    // Keep private copies so that callers may pass temporaries.
    owned_.push_back(copy_type(mem_type));
    const hid_t m = owned_.back().id();
    owned_.push_back(copy_type(file_type));
    const hid_t f = owned_.back().id();
    members_.push_back({name, offset, m, f});
    names_.push_back(name);
    return *this;
}

datatype compound_builder::memory_type() const
{
    datatype t(check(H5Tcreate(H5T_COMPOUND, size_), "H5Tcreate", "compound memory type"));
    for (const auto& m : members_) check(H5Tinsert(t.id(), m.name.c_str(), m.offset, m.mem), "H5Tinsert", m.name);
    return t;
}

datatype compound_builder::file_type() const
{
    std::size_t total = 0;
    for (const auto& m : members_) total += H5Tget_size(m.file);
    datatype t(check(H5Tcreate(H5T_COMPOUND, total), "H5Tcreate", "compound file type"));
    std::size_t off = 0;
    for (const auto& m : members_) {
        check(H5Tinsert(t.id(), m.name.c_str(), off, m.file), "H5Tinsert", m.name);
        off += H5Tget_size(m.file);
    }
    return t;
}

// --- attributes ----------------------------------------------------------------------------------------------

void write_attribute(hid_t obj, const std::string& name, std::string_view value)
{
    write_attribute_strings_shaped(obj, name,
                                   std::span<const std::string>(std::vector<std::string>{std::string(value)}), false);
}

void write_attribute_f64(hid_t obj, const std::string& name, double value)
{
    quiet_errors();
    write_scalar_attribute(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, value);
}

void write_attribute_i64(hid_t obj, const std::string& name, std::int64_t value)
{
    quiet_errors();
    write_scalar_attribute(obj, name, H5T_STD_I64LE, H5T_NATIVE_INT64, value);
}

void write_attribute_u64(hid_t obj, const std::string& name, std::uint64_t value)
{
    quiet_errors();
    write_scalar_attribute(obj, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, value);
}

void write_attribute_strings(hid_t obj, const std::string& name, std::span<const std::string> values)
{
    write_attribute_strings_shaped(obj, name, values, true);
}

void write_attribute_f64s(hid_t obj, const std::string& name, std::span<const double> values)
{
    quiet_errors();
    const hsize_t n = values.size();
    dataspace s = simple_space(std::span<const hsize_t>(&n, 1));
    attribute a = create_or_open_attribute(obj, name, H5T_IEEE_F64LE, s.id());
    const double none = 0.0; // H5Awrite refuses a null buffer, which an empty span may hold
    check(H5Awrite(a.id(), H5T_NATIVE_DOUBLE, values.empty() ? &none : values.data()), "H5Awrite",
          object_name(obj) + "@" + name);
}

bool has_attribute(hid_t obj, const std::string& name)
{
    quiet_errors();
    const htri_t e = H5Aexists(obj, name.c_str());
    check(e, "H5Aexists", object_name(obj) + "@" + name);
    return e > 0;
}

std::vector<std::string> read_attribute_strings(hid_t obj, const std::string& name)
{
    quiet_errors();
    const std::string what = object_name(obj) + "@" + name;
    attribute a(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "H5Aopen", what));
    datatype t(check(H5Aget_type(a.id()), "H5Aget_type", what));
    dataspace s(check(H5Aget_space(a.id()), "H5Aget_space", what));
    const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(s.id()));
    if (n == 0) return {}; // an empty list (H5Aread refuses the buffer of zero elements)
    return read_strings(t.id(), n, what, [&a](hid_t mt, void* buf) { return H5Aread(a.id(), mt, buf); });
}

std::string read_attribute_string(hid_t obj, const std::string& name)
{
    auto v = read_attribute_strings(obj, name);
    if (v.size() != 1) throw error("attribute " + object_name(obj) + "@" + name + " is not a single string");
    return v.front();
}

double read_attribute_f64(hid_t obj, const std::string& name)
{
    quiet_errors();
    return read_scalar_attribute<double>(obj, name, H5T_NATIVE_DOUBLE);
}

std::vector<double> read_attribute_f64s(hid_t obj, const std::string& name)
{
    quiet_errors();
    const std::string what = object_name(obj) + "@" + name;
    attribute a(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "H5Aopen", what));
    dataspace s(check(H5Aget_space(a.id()), "H5Aget_space", what));
    std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s.id())));
    if (!v.empty()) check(H5Aread(a.id(), H5T_NATIVE_DOUBLE, v.data()), "H5Aread", what);
    return v;
}

std::int64_t read_attribute_i64(hid_t obj, const std::string& name)
{
    quiet_errors();
    return read_scalar_attribute<std::int64_t>(obj, name, H5T_NATIVE_INT64);
}

std::uint64_t read_attribute_u64(hid_t obj, const std::string& name)
{
    quiet_errors();
    return read_scalar_attribute<std::uint64_t>(obj, name, H5T_NATIVE_UINT64);
}

// --- datasets ------------------------------------------------------------------------------------------------

dataset create_dataset(hid_t loc, const std::string& name, hid_t file_type, std::span<const hsize_t> d,
                       std::span<const hsize_t> maxd, const dataset_options& o)
{
    quiet_errors();
    dataspace s = simple_space(d, maxd);
    plist dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate", name));
    if (!o.chunk.empty()) {
        check(H5Pset_chunk(dcpl.id(), static_cast<int>(o.chunk.size()), o.chunk.data()), "H5Pset_chunk", name);
        if (o.shuffle) check(H5Pset_shuffle(dcpl.id()), "H5Pset_shuffle", name);
        if (o.gzip_level > 0)
            check(H5Pset_deflate(dcpl.id(), static_cast<unsigned>(o.gzip_level)), "H5Pset_deflate", name);
        // Last in the pipeline: the checksum covers the bytes as stored, so any damage on disk fails the read.
        check(H5Pset_fletcher32(dcpl.id()), "H5Pset_fletcher32", name);
    }
    if (o.allocate_early) check(H5Pset_alloc_time(dcpl.id(), H5D_ALLOC_TIME_EARLY), "H5Pset_alloc_time", name);
    if (o.fill_value != nullptr) {
        const hid_t ft = o.fill_type >= 0 ? o.fill_type : file_type;
        check(H5Pset_fill_value(dcpl.id(), ft, o.fill_value), "H5Pset_fill_value", name);
    }
    return dataset(check(H5Dcreate2(loc, name.c_str(), file_type, s.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
                         "H5Dcreate2", name));
}

dataset create_scalar_dataset(hid_t loc, const std::string& name, hid_t file_type)
{
    quiet_errors();
    dataspace s = simple_space({});
    return dataset(check(H5Dcreate2(loc, name.c_str(), file_type, s.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                         "H5Dcreate2", name));
}

void write_string_dataset(hid_t loc, const std::string& name, std::string_view text)
{
    quiet_errors();
    datatype t = string_type(text.size() + 1);
    // Pure ASCII text is labelled ASCII: Octave's load (7.x) stops reading a file at a UTF-8 string dataset.
    const bool ascii =
        std::all_of(text.begin(), text.end(), [](char c) { return static_cast<unsigned char>(c) < 0x80; });
    if (ascii) check(H5Tset_cset(t.id(), H5T_CSET_ASCII), "H5Tset_cset", name);
    dataset ds = create_scalar_dataset(loc, name, t.id());
    std::string buf(text);
    check(H5Dwrite(ds.id(), t.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.c_str()), "H5Dwrite", name);
}

std::string read_string_dataset(hid_t loc, const std::string& name)
{
    quiet_errors();
    dataset ds = open_dataset(loc, name);
    datatype t(check(H5Dget_type(ds.id()), "H5Dget_type", name));
    auto v = read_strings(t.id(), 1, name, [&ds](hid_t mt, void* buf) {
        return H5Dread(ds.id(), mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
    });
    return v.front();
}

std::vector<hsize_t> dims(hid_t ds)
{
    quiet_errors();
    dataspace s(check(H5Dget_space(ds), "H5Dget_space", object_name(ds)));
    const int r = H5Sget_simple_extent_ndims(s.id());
    check(r, "H5Sget_simple_extent_ndims", object_name(ds));
    std::vector<hsize_t> d(static_cast<std::size_t>(r));
    if (r > 0)
        check(H5Sget_simple_extent_dims(s.id(), d.data(), nullptr), "H5Sget_simple_extent_dims", object_name(ds));
    return d;
}

void ensure_extent0(hid_t ds, hsize_t n0)
{
    auto d = dims(ds);
    if (d.empty()) throw error("ensure_extent0 on scalar dataset " + object_name(ds));
    if (d[0] >= n0) return;
    d[0] = n0;
    check(H5Dset_extent(ds, d.data()), "H5Dset_extent", object_name(ds));
}

void set_extent(hid_t ds, std::span<const hsize_t> new_dims)
{
    quiet_errors();
    check(H5Dset_extent(ds, new_dims.data()), "H5Dset_extent", object_name(ds));
}

namespace {

// File and memory selections and transfer properties of one hyperslab block of a dataset.
struct block_selection {
    std::string what;
    dataspace file_space;
    dataspace memory_space;
    plist transfer;
};

block_selection select_block(hid_t ds, hid_t mem_type, std::span<const hsize_t> offset, std::span<const hsize_t> count)
{
    quiet_errors();
    std::string what = object_name(ds);
    dataspace fs(check(H5Dget_space(ds), "H5Dget_space", what));
    check(H5Sselect_hyperslab(fs.id(), H5S_SELECT_SET, offset.data(), nullptr, count.data(), nullptr),
          "H5Sselect_hyperslab", what);
    hsize_t n = 1;
    for (auto c : count) n *= c;
    plist dxpl = transfer_plist(ds, mem_type, n);
    return {std::move(what), std::move(fs), simple_space(count), std::move(dxpl)};
}

} // namespace

void write_block(hid_t ds, hid_t mem_type, std::span<const hsize_t> offset, std::span<const hsize_t> count,
                 const void* data)
{
    const block_selection b = select_block(ds, mem_type, offset, count);
    check(H5Dwrite(ds, mem_type, b.memory_space.id(), b.file_space.id(), b.transfer.id(), data), "H5Dwrite", b.what);
}

void write_raw_chunk(hid_t ds, std::span<const hsize_t> offset, std::span<const unsigned char> bytes)
{
    quiet_errors();
    check(H5Dwrite_chunk(ds, H5P_DEFAULT, 0, offset.data(), bytes.size(), bytes.data()), "H5Dwrite_chunk",
          object_name(ds));
}

void read_block(hid_t ds, hid_t mem_type, std::span<const hsize_t> offset, std::span<const hsize_t> count, void* data)
{
    const block_selection b = select_block(ds, mem_type, offset, count);
    check(H5Dread(ds, mem_type, b.memory_space.id(), b.file_space.id(), b.transfer.id(), data), "H5Dread", b.what);
}

void write_all(hid_t ds, hid_t mem_type, const void* data)
{
    quiet_errors();
    plist dxpl = transfer_plist(ds, mem_type, element_count(ds));
    check(H5Dwrite(ds, mem_type, H5S_ALL, H5S_ALL, dxpl.id(), data), "H5Dwrite", object_name(ds));
}

void read_all(hid_t ds, hid_t mem_type, void* data)
{
    quiet_errors();
    plist dxpl = transfer_plist(ds, mem_type, element_count(ds));
    check(H5Dread(ds, mem_type, H5S_ALL, H5S_ALL, dxpl.id(), data), "H5Dread", object_name(ds));
}

hsize_t element_count(hid_t ds)
{
    quiet_errors();
    dataspace s(check(H5Dget_space(ds), "H5Dget_space", object_name(ds)));
    const hssize_t n = H5Sget_simple_extent_npoints(s.id());
    check(static_cast<hid_t>(n), "H5Sget_simple_extent_npoints", object_name(ds));
    return static_cast<hsize_t>(n);
}

std::vector<unsigned char> read_raw(hid_t ds)
{
    quiet_errors();
    datatype t(check(H5Dget_type(ds), "H5Dget_type", object_name(ds)));
    const std::size_t size = H5Tget_size(t.id());
    std::vector<unsigned char> buf(size * element_count(ds));
    if (!buf.empty()) read_all(ds, t.id(), buf.data());
    return buf;
}

// --- dimension scales ----------------------------------------------------------------------------------------

void make_dimension_scale(hid_t ds, const std::string& name)
{
    quiet_errors();
    check(H5DSset_scale(ds, name.c_str()), "H5DSset_scale", object_name(ds));
}

void attach_dimension_scale(hid_t ds, hid_t scale, unsigned dim)
{
    quiet_errors();
    check(H5DSattach_scale(ds, scale, dim), "H5DSattach_scale", object_name(ds) + " <- " + object_name(scale));
    if (H5Aexists(scale, "REFERENCE_LIST") > 0)
        check(H5Adelete(scale, "REFERENCE_LIST"), "H5Adelete REFERENCE_LIST", object_name(scale));
}

// --- introspection -------------------------------------------------------------------------------------------

std::string describe_type(hid_t type)
{
    std::string s;
    switch (H5Tget_class(type)) {
    case H5T_FLOAT:
        s = "float";
        s += std::to_string(8 * H5Tget_size(type));
        return s;
    case H5T_INTEGER:
        s = H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int";
        s += std::to_string(8 * H5Tget_size(type));
        return s;
    case H5T_STRING:
        s = "string[";
        s += H5Tis_variable_str(type) > 0 ? std::string("vlen") : std::to_string(H5Tget_size(type));
        s += "]";
        return s;
    case H5T_COMPOUND: {
        s = "compound{";
        const int n = H5Tget_nmembers(type);
        for (int i = 0; i < n; ++i) {
            char* name = H5Tget_member_name(type, static_cast<unsigned>(i));
            if (i > 0) s += ",";
            s += name ? name : "?";
            H5free_memory(name);
        }
        s += "}";
        return s;
    }
    case H5T_REFERENCE:
        return "reference";
    case H5T_VLEN:
        return "vlen";
    default:
        return "other";
    }
}

namespace {

void describe_into(hid_t loc, const std::string& path, std::vector<object_description>& out)
{
    for (const auto& name : list_links(loc)) {
        H5L_info_t li{};
        check(H5Lget_info(loc, name.c_str(), &li, H5P_DEFAULT), "H5Lget_info", name);
        if (li.type != H5L_TYPE_HARD) continue;
        object o(check(H5Oopen(loc, name.c_str(), H5P_DEFAULT), "H5Oopen", path + name));
        object_description d;
        d.path = path + name;
        const H5I_type_t t = H5Iget_type(o.id());
        if (t == H5I_GROUP) {
            d.is_group = true;
            out.push_back(d);
            describe_into(o.id(), d.path + "/", out);
            continue;
        }
        if (t != H5I_DATASET) continue;
        d.dims = dims(o.id());
        datatype ty(check(H5Dget_type(o.id()), "H5Dget_type", d.path));
        d.type = describe_type(ty.id());
        if (has_attribute(o.id(), "units")) {
            const auto u = read_attribute_strings(o.id(), "units");
            for (std::size_t i = 0; i < u.size(); ++i) d.units += (i ? ", " : "") + u[i];
        }
        out.push_back(std::move(d));
    }
}

} // namespace

void verify_dataset(hid_t ds)
{
    quiet_errors();
    const std::string what = object_name(ds);
    datatype t(check(H5Dget_type(ds), "H5Dget_type", what));
    const std::vector<hsize_t> d = dims(ds);
    plist dcpl(check(H5Dget_create_plist(ds), "H5Dget_create_plist", what));
    const bool chunked = H5Pget_layout(dcpl.id()) == H5D_CHUNKED;
    const std::size_t elem = H5Tget_size(t.id());
    if (d.empty() || !chunked) {
        std::vector<unsigned char> buf(elem * element_count(ds));
        if (!buf.empty()) read_all(ds, t.id(), buf.data());
        return;
    }
    // Chunk by chunk along dimension 0, so that memory stays one row of chunks.
    std::vector<hsize_t> chunk(d.size());
    check(H5Pget_chunk(dcpl.id(), static_cast<int>(chunk.size()), chunk.data()), "H5Pget_chunk", what);
    std::vector<hsize_t> offset(d.size(), 0);
    std::vector<hsize_t> count = d;
    hsize_t rest = 1;
    for (std::size_t k = 1; k < d.size(); ++k) rest *= d[k];
    std::vector<unsigned char> buf;
    for (hsize_t row = 0; row < d[0]; row += chunk[0]) {
        offset[0] = row;
        count[0] = std::min(chunk[0], d[0] - row);
        buf.resize(elem * count[0] * rest);
        if (!buf.empty()) read_block(ds, t.id(), offset, count, buf.data());
    }
}

void verify_datasets(hid_t loc, std::string_view skip_prefix)
{
    quiet_errors();
    for (const auto& o : describe_objects(loc)) {
        if (o.is_group) continue;
        if (!skip_prefix.empty() && o.path.rfind(skip_prefix, 0) == 0) continue;
        dataset ds = open_dataset(loc, o.path);
        try {
            verify_dataset(ds.id());
        } catch (const error& e) {
            throw error("dataset " + o.path + " is damaged: " + e.what());
        }
    }
}

std::vector<object_description> describe_objects(hid_t loc)
{
    quiet_errors();
    std::vector<object_description> out;
    std::string base = object_name(loc);
    if (base.empty() || base.back() != '/') base += "/";
    describe_into(loc, base, out);
    return out;
}

} // namespace relmc::h5
