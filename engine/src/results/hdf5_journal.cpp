// The journaling HDF5 file driver; see hdf5_journal.hpp for why and how.
#include "results/hdf5_journal.hpp"

#include "relmc/engine/results/hdf5_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

namespace relmc::h5 {

namespace {

// A write held until the next commit: `bytes` at `offset`.
struct held_write {
    std::uint64_t offset = 0;
    std::vector<unsigned char> bytes;
};

struct journal_state {
    int fd = -1;
    bool writable = false;
    std::string path;
    dev_t device = 0;
    ino_t inode = 0;
    haddr_t eoa = 0;
    haddr_t eof = 0;   // [bytes] the file's size on disk (never shrunk while open: see journal_truncate)
    haddr_t limit = 0; // [bytes] what the last checkpoint may reference lies below: changes there are held
    std::vector<held_write> held;
};

// What the driver hands HDF5: its public part first (HDF5 passes &pub back to every callback), then the state.
struct journal_file {
    H5FD_t pub;
    journal_state* state;
};

// The journal is written at the end of the file itself, past everything either checkpoint references, and ends at
// the file's end: [magic][count][per write: offset, length, bytes][checksum][start][trailer]. In the file, not
// beside it, so that it lands in the disk blocks the result writer reserves past the end (output_file.hpp
// reserve_blocks) and a full disk cannot fail a commit; and so that a file renamed while open keeps it.
constexpr std::array<char, 8> journal_magic{'R', 'E', 'L', 'M', 'C', 'J', 'N', '1'};
constexpr std::array<char, 8> journal_trailer{'C', 'O', 'M', 'M', 'I', 'T', 'T', 'D'};
constexpr std::size_t tail_bytes = 24; // checksum, start, trailer

// Push an entry on HDF5's error stack naming the driver, the file and the system's reason.
void push_error(const char* func, H5E_minor_t minor, const std::string& what)
{
    H5Epush2(H5E_DEFAULT, __FILE__, func, __LINE__, H5E_ERR_CLS, H5E_VFL, minor, "%s", what.c_str());
}

// FNV-1a, 64 bits: tells a complete journal from one cut short or from the bytes of anything else.
std::uint64_t fnv1a(const unsigned char* p, std::size_t n)
{
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ULL;
    return h;
}

void append_u64(std::vector<unsigned char>& out, std::uint64_t v)
{
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
}

std::uint64_t read_u64(const unsigned char* p)
{
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t{p[i]} << (8 * i);
    return v;
}

bool write_all(int fd, const unsigned char* p, std::size_t n, off_t at)
{
    while (n > 0) {
        const ssize_t w = pwrite(fd, p, n, at);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) return false;
        p += w;
        n -= static_cast<std::size_t>(w);
        at += w;
    }
    return true;
}

// Read [at, at + n) of the file on disk; bytes past its end read as zeros (as HDF5's sec2 driver does).
bool read_all(int fd, unsigned char* p, std::size_t n, off_t at)
{
    while (n > 0) {
        const ssize_t r = pread(fd, p, n, at);
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) return false;
        if (r == 0) {
            std::memset(p, 0, n);
            return true;
        }
        p += r;
        n -= static_cast<std::size_t>(r);
        at += r;
    }
    return true;
}

haddr_t file_size(int fd)
{
    struct stat st {};
    return fstat(fd, &st) == 0 ? static_cast<haddr_t>(st.st_size) : HADDR_UNDEF;
}

std::vector<unsigned char> encode_journal(const std::vector<held_write>& writes, std::uint64_t start)
{
    std::vector<unsigned char> out(journal_magic.begin(), journal_magic.end());
    append_u64(out, writes.size());
    for (const held_write& w : writes) {
        append_u64(out, w.offset);
        append_u64(out, w.bytes.size());
        out.insert(out.end(), w.bytes.begin(), w.bytes.end());
    }
    append_u64(out, fnv1a(out.data(), out.size()));
    append_u64(out, start);
    out.insert(out.end(), journal_trailer.begin(), journal_trailer.end());
    return out;
}

// The writes of the complete journal that ends the file (of `size` bytes); false if there is none.
bool read_journal(int fd, haddr_t size, std::vector<held_write>& writes, haddr_t& start)
{
    if (size < tail_bytes + journal_magic.size() + 8) return false;
    std::array<unsigned char, tail_bytes> tail{};
    if (!read_all(fd, tail.data(), tail.size(), static_cast<off_t>(size - tail_bytes))) return false;
    if (!std::equal(journal_trailer.begin(), journal_trailer.end(), tail.begin() + 16)) return false;
    start = read_u64(tail.data() + 8);
    if (start > size - tail_bytes - journal_magic.size() - 8) return false;
    std::vector<unsigned char> body(size - tail_bytes - start);
    if (!read_all(fd, body.data(), body.size(), static_cast<off_t>(start))) return false;
    if (read_u64(tail.data()) != fnv1a(body.data(), body.size())) return false;
    if (!std::equal(journal_magic.begin(), journal_magic.end(), body.begin())) return false;
    std::size_t at = journal_magic.size();
    const std::uint64_t n = read_u64(body.data() + at);
    at += 8;
    for (std::uint64_t i = 0; i < n; ++i) {
        if (body.size() - at < 16) return false;
        held_write w;
        w.offset = read_u64(body.data() + at);
        const std::uint64_t len = read_u64(body.data() + at + 8);
        at += 16;
        if (len > body.size() - at) return false;
        const auto from = body.begin() + static_cast<std::ptrdiff_t>(at);
        w.bytes.assign(from, from + static_cast<std::ptrdiff_t>(len));
        at += len;
        writes.push_back(std::move(w));
    }
    return at == body.size();
}

commit_stop g_stop; // tests only: stop_commits_for_test

// Apply the journal's writes, then zero its trailer: the journal is spent (the file keeps its bytes as slack past
// the end of address, which HDF5 ignores and the next journal or allocation overwrites).
bool apply_journal(int fd, const std::vector<held_write>& writes, haddr_t size)
{
    std::size_t applied = 0;
    for (const held_write& w : writes) {
        if (g_stop.applied_ops >= 0 && applied++ == static_cast<std::size_t>(g_stop.applied_ops)) _exit(86);
        if (!write_all(fd, w.bytes.data(), w.bytes.size(), static_cast<off_t>(w.offset))) return false;
    }
    const std::array<unsigned char, 8> zeros{};
    return write_all(fd, zeros.data(), zeros.size(), static_cast<off_t>(size - zeros.size()));
}

// Finish the commit a killed writer left, unless a live process holds the file's lock. `fd` is the driver's
// descriptor; a read-only open uses a read-write descriptor of its own for it when it may.
bool recover(const std::string& file, int fd, bool writable)
{
    const haddr_t size = file_size(fd);
    std::vector<held_write> writes;
    haddr_t start = 0;
    if (size == HADDR_UNDEF || !read_journal(fd, size, writes, start)) return true; // none: the usual case
    const int lfd = writable ? fd : open(file.c_str(), O_RDWR | O_CLOEXEC);
    if (lfd < 0) {
        push_error("recover", H5E_CANTOPENFILE,
                   file + " ends with a checkpoint not yet applied; open it once with write access to finish it");
        return false;
    }
    bool ok = true;
    if (flock(lfd, LOCK_EX | LOCK_NB) == 0) { // no live writer (nor reader) has the file open
        if (!apply_journal(lfd, writes, size)) {
            push_error("recover", H5E_WRITEERROR,
                       file + ": finishing its last checkpoint failed: " + std::strerror(errno));
            ok = false;
        }
        flock(lfd, LOCK_UN);
    }
    if (lfd != fd) ::close(lfd);
    return ok;
}

// Write the held writes as a journal at the end of the file, apply them, spend the journal: the file is now this
// flush's state.
herr_t commit(journal_state& f)
{
    if (!f.writable) return 0;
    // The superblock about to be committed records `eoa`: the file must reach it (HDF5 refuses a file shorter
    // than its end of address). Growing the file only adds zeros past its end, which no state references.
    if (f.eof < f.eoa) {
        if (ftruncate(f.fd, static_cast<off_t>(f.eoa)) != 0) {
            push_error("commit", H5E_WRITEERROR, f.path + ": " + std::strerror(errno));
            return -1;
        }
        f.eof = f.eoa;
    }
    if (f.held.empty()) { // every write went past the limit: the file on disk already is this flush's state
        f.limit = f.eoa;
        return 0;
    }
    // Past everything the last checkpoint (below `limit`) and this one (below `eoa`) reference, and ending at or
    // past the file's end, where recovery looks for it.
    std::size_t length = tail_bytes + journal_magic.size() + 8;
    for (const held_write& w : f.held) length += 16 + w.bytes.size();
    const haddr_t floor = std::max(f.limit, f.eoa);
    const haddr_t start = std::max(floor, f.eof > length ? f.eof - length : 0);
    const std::vector<unsigned char> journal = encode_journal(f.held, start);
    const haddr_t end = start + journal.size();
    const std::size_t n = g_stop.journal_bytes >= 0
                              ? std::min(journal.size(), static_cast<std::size_t>(g_stop.journal_bytes))
                              : journal.size();
    if (!write_all(f.fd, journal.data(), n, static_cast<off_t>(start))) {
        push_error("commit", H5E_WRITEERROR,
                   f.path + ": writing the checkpoint's journal failed: " + std::strerror(errno));
        return -1; // the file stays at its last checkpoint
    }
    if (g_stop.journal_bytes >= 0) _exit(86);
    f.eof = std::max(f.eof, end);
    if (!apply_journal(f.fd, f.held, end)) { // the journal stays: the next open applies it
        push_error("commit", H5E_WRITEERROR, f.path + ": applying the checkpoint failed: " + std::strerror(errno));
        return -1;
    }
    f.held.clear();
    f.limit = f.eoa;
    return 0;
}

journal_state& self(const H5FD_t* f)
{
    return *reinterpret_cast<const journal_file*>(f)->state;
}

H5FD_t* journal_open(const char* name, unsigned flags, hid_t /*fapl*/, haddr_t maxaddr)
{
    if (name == nullptr || *name == '\0' || maxaddr == 0 || maxaddr == HADDR_UNDEF) {
        push_error("journal_open", H5E_BADVALUE, "invalid file name or address space");
        return nullptr;
    }
    const bool writable = (flags & H5F_ACC_RDWR) != 0;
    int o = writable ? O_RDWR : O_RDONLY;
    if ((flags & H5F_ACC_TRUNC) != 0) o |= O_TRUNC;
    if ((flags & H5F_ACC_CREAT) != 0) o |= O_CREAT;
    if ((flags & H5F_ACC_EXCL) != 0) o |= O_EXCL;
    const int fd = open(name, o | O_CLOEXEC, 0666);
    if (fd < 0) {
        push_error("journal_open", H5E_CANTOPENFILE, std::string(name) + ": " + std::strerror(errno));
        return nullptr;
    }
    if (!recover(name, fd, writable)) {
        ::close(fd);
        return nullptr;
    }
    struct stat st {};
    if (fstat(fd, &st) != 0) {
        push_error("journal_open", H5E_CANTOPENFILE, std::string(name) + ": " + std::strerror(errno));
        ::close(fd);
        return nullptr;
    }
    auto* f = new journal_state;
    f->fd = fd;
    f->writable = writable;
    f->path = name;
    f->device = st.st_dev;
    f->inode = st.st_ino;
    f->eof = static_cast<haddr_t>(st.st_size);
    f->limit = f->eof;
    auto* handle = new journal_file{};
    handle->state = f;
    return &handle->pub;
}

herr_t journal_close(H5FD_t* file)
{
    auto* handle = reinterpret_cast<journal_file*>(file);
    journal_state& f = *handle->state;
    herr_t r = commit(f);
    // Committed: the slack past the end of address (spent journals) goes, as HDF5's own driver would leave it.
    if (r >= 0 && f.writable && f.eof > f.eoa && ftruncate(f.fd, static_cast<off_t>(f.eoa)) != 0) {
        push_error("journal_close", H5E_SEEKERROR, f.path + ": " + std::strerror(errno));
        r = -1;
    }
    ::close(f.fd);
    delete handle->state;
    delete handle;
    return r;
}

int journal_cmp(const H5FD_t* a, const H5FD_t* b)
{
    const journal_state& x = self(a);
    const journal_state& y = self(b);
    if (x.device != y.device) return x.device < y.device ? -1 : 1;
    if (x.inode != y.inode) return x.inode < y.inode ? -1 : 1;
    return 0;
}

herr_t journal_query(const H5FD_t* /*file*/, unsigned long* flags)
{
    if (flags != nullptr)
        *flags = H5FD_FEAT_AGGREGATE_METADATA | H5FD_FEAT_ACCUMULATE_METADATA | H5FD_FEAT_DATA_SIEVE |
                 H5FD_FEAT_AGGREGATE_SMALLDATA | H5FD_FEAT_POSIX_COMPAT_HANDLE;
    return 0;
}

haddr_t journal_get_eoa(const H5FD_t* file, H5FD_mem_t /*type*/)
{
    return self(file).eoa;
}

herr_t journal_set_eoa(H5FD_t* file, H5FD_mem_t /*type*/, haddr_t addr)
{
    self(file).eoa = addr;
    return 0;
}

haddr_t journal_get_eof(const H5FD_t* file, H5FD_mem_t /*type*/)
{
    return self(file).eof;
}

herr_t journal_get_handle(H5FD_t* file, hid_t /*fapl*/, void** handle)
{
    if (handle == nullptr) return -1;
    *handle = &self(file).fd;
    return 0;
}

herr_t journal_read(H5FD_t* file, H5FD_mem_t /*type*/, hid_t /*dxpl*/, haddr_t addr, size_t size, void* buffer)
{
    const journal_state& f = self(file);
    auto* out = static_cast<unsigned char*>(buffer);
    if (!read_all(f.fd, out, size, static_cast<off_t>(addr))) {
        push_error("journal_read", H5E_READERROR, f.path + ": " + std::strerror(errno));
        return -1;
    }
    const haddr_t end = addr + size;
    for (const held_write& op : f.held) { // in order: later writes win
        const haddr_t lo = std::max<haddr_t>(op.offset, addr);
        const haddr_t hi = std::min<haddr_t>(op.offset + op.bytes.size(), end);
        if (lo < hi) std::memcpy(out + (lo - addr), op.bytes.data() + (lo - op.offset), hi - lo);
    }
    return 0;
}

herr_t journal_write(H5FD_t* file, H5FD_mem_t /*type*/, hid_t /*dxpl*/, haddr_t addr, size_t size, const void* buffer)
{
    journal_state& f = self(file);
    const auto* in = static_cast<const unsigned char*>(buffer);
    const haddr_t end = addr + size;
    // Bytes below the limit wait for the commit; the rest go to the file now.
    const haddr_t split = std::clamp<haddr_t>(f.limit, addr, end);
    if (split > addr) f.held.push_back({addr, std::vector<unsigned char>(in, in + (split - addr))});
    if (end > split && !write_all(f.fd, in + (split - addr), end - split, static_cast<off_t>(split))) {
        push_error("journal_write", H5E_WRITEERROR, f.path + ": " + std::strerror(errno));
        return -1;
    }
    f.eof = std::max(f.eof, end);
    return 0;
}

herr_t journal_flush(H5FD_t* file, hid_t /*dxpl*/, hbool_t /*closing*/)
{
    return commit(self(file));
}

// HDF5 asks for the file's size to be its end of address at every flush. Growing is done (the end of address must
// be inside the file); shrinking waits for close, since the bytes past the end of address may be the last
// checkpoint's (HDF5 gave them back after it), a journal, or blocks the writer reserved there (output_file.hpp).
herr_t journal_truncate(H5FD_t* file, hid_t /*dxpl*/, hbool_t /*closing*/)
{
    journal_state& f = self(file);
    if (f.eoa <= f.eof) return 0;
    if (ftruncate(f.fd, static_cast<off_t>(f.eoa)) != 0) {
        push_error("journal_truncate", H5E_SEEKERROR, f.path + ": " + std::strerror(errno));
        return -1;
    }
    f.eof = f.eoa;
    return 0;
}

herr_t journal_lock(H5FD_t* file, hbool_t rw)
{
    if (flock(self(file).fd, (rw ? LOCK_EX : LOCK_SH) | LOCK_NB) == 0 || errno == ENOSYS) return 0;
    push_error("journal_lock", H5E_CANTLOCKFILE, self(file).path + ": unable to lock file: " + std::strerror(errno));
    return -1;
}

herr_t journal_unlock(H5FD_t* file)
{
    if (flock(self(file).fd, LOCK_UN) == 0 || errno == ENOSYS) return 0;
    push_error("journal_unlock", H5E_CANTUNLOCKFILE, self(file).path + ": " + std::strerror(errno));
    return -1;
}

H5FD_class_t journal_class()
{
    H5FD_class_t c{};
    c.name = "relmc_journal";
    c.maxaddr = (haddr_t{1} << (8 * sizeof(off_t) - 1)) - 1;
    c.fc_degree = H5F_CLOSE_WEAK;
    c.open = journal_open;
    c.close = journal_close;
    c.cmp = journal_cmp;
    c.query = journal_query;
    c.get_eoa = journal_get_eoa;
    c.set_eoa = journal_set_eoa;
    c.get_eof = journal_get_eof;
    c.get_handle = journal_get_handle;
    c.read = journal_read;
    c.write = journal_write;
    c.flush = journal_flush;
    c.truncate = journal_truncate;
    c.lock = journal_lock;
    c.unlock = journal_unlock;
    const H5FD_mem_t map[] = H5FD_FLMAP_DICHOTOMY;
    std::copy(std::begin(map), std::end(map), std::begin(c.fl_map));
    return c;
}

} // namespace

hid_t journal_driver()
{
    static const H5FD_class_t cls = journal_class();
    static std::once_flag once;
    static hid_t id = -1;
    std::call_once(once, [] { id = H5FDregister(&cls); });
    return id;
}

void stop_commits_for_test(commit_stop at)
{
    g_stop = at;
}

void use_journal_driver(hid_t fapl)
{
    const hid_t id = journal_driver();
    if (id < 0 || H5Pset_driver(fapl, id, nullptr) < 0)
        throw error("H5Pset_driver failed: cannot select the journaling HDF5 driver");
}

} // namespace relmc::h5
