// The output path's life cycle below HDF5; see output_file.hpp.
#include "relmc/engine/results/output_file.hpp"

#include <fmt/core.h>

#include <array>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <string>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

namespace relmc {

namespace {

std::filesystem::path directory_of(const std::filesystem::path& output)
{
    const std::filesystem::path dir = output.parent_path();
    return dir.empty() ? std::filesystem::path(".") : dir;
}

std::string reason(int err)
{
    return std::strerror(err);
}

// The registered file under construction, as a fixed buffer a signal handler can read.
std::array<char, PATH_MAX> g_partial{};

std::string lock_owner(const std::filesystem::path& sidecar)
{
    std::FILE* f = std::fopen(sidecar.c_str(), "r");
    if (f == nullptr) return "another process";
    long pid = 0;
    const int n = std::fscanf(f, "%ld", &pid);
    std::fclose(f);
    return n == 1 && pid > 0 ? fmt::format("relmc process {}", pid) : std::string("another process");
}

} // namespace

std::filesystem::path lock_path(const std::filesystem::path& output)
{
    // The file's identity, not the name it was given: a symlink to it, "./a.h5", "dir/../a.h5" all resolve to
    // the one path, so they take the one lock. weakly_canonical resolves every symlink of the part that exists.
    std::error_code ec;
    const std::filesystem::path real = std::filesystem::weakly_canonical(std::filesystem::absolute(output, ec), ec);
    if (ec) throw output_error(fmt::format("{}: cannot resolve the path: {}", output.string(), ec.message()));
    return real.string() + ".lock";
}

output_lock output_lock::acquire(const std::filesystem::path& output)
{
    const std::filesystem::path sidecar = lock_path(output);
    for (int attempt = 0; attempt < 8; ++attempt) {
        const int fd = ::open(sidecar.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        if (fd < 0)
            throw output_error(fmt::format("{}: cannot create the lock file {}: {}", output.string(), sidecar.string(),
                                           reason(errno)));
        if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
            const int err = errno;
            ::close(fd);
            if (err == EWOULDBLOCK)
                throw output_error(fmt::format("{}: is being written by {} (lock {}); wait for it to finish or stop it",
                                               output.string(), lock_owner(sidecar), sidecar.string()));
            throw output_error(fmt::format("{}: cannot lock {}: {}", output.string(), sidecar.string(), reason(err)));
        }
        // The previous owner may have unlinked the sidecar between our open and our flock: then we hold a lock
        // on a file nobody else will see; try again on the one on disk.
        struct stat held {};
        struct stat on_disk {};
        if (::fstat(fd, &held) == 0 && ::stat(sidecar.c_str(), &on_disk) == 0 && held.st_ino == on_disk.st_ino &&
            held.st_dev == on_disk.st_dev) {
            const std::string pid = fmt::format("{}\n", static_cast<long>(::getpid()));
            if (::ftruncate(fd, 0) == 0) {
                const ssize_t w = ::pwrite(fd, pid.data(), pid.size(), 0);
                (void)w; // the pid is for messages only
            }
            output_lock l;
            l.fd_ = fd;
            l.sidecar_ = sidecar;
            return l;
        }
        ::close(fd);
    }
    throw output_error(
        fmt::format("{}: could not take the lock {} (it keeps being replaced)", output.string(), sidecar.string()));
}

output_lock::output_lock(output_lock&& o) noexcept : fd_(o.fd_), sidecar_(std::move(o.sidecar_))
{
    o.fd_ = -1;
}

output_lock& output_lock::operator=(output_lock&& o) noexcept
{
    if (this != &o) {
        release();
        fd_ = o.fd_;
        sidecar_ = std::move(o.sidecar_);
        o.fd_ = -1;
    }
    return *this;
}

output_lock::~output_lock()
{
    release();
}

void output_lock::release() noexcept
{
    if (fd_ < 0) return;
    ::unlink(sidecar_.c_str()); // while still locked: a waiting acquirer re-checks the inode and retries
    ::close(fd_);
    fd_ = -1;
}

void check_output_path(const std::filesystem::path& output, bool must_exist)
{
    const std::string p = output.string();
    if (p.empty()) throw output_error("the output path is empty");
    if (output.filename().empty() || output.filename() == "." || output.filename() == "..")
        throw output_error(fmt::format("{}: is a directory, not a result file name", p));
    const std::filesystem::path dir = directory_of(output);
    struct stat st {};
    if (::stat(dir.c_str(), &st) != 0)
        throw output_error(fmt::format("{}: cannot write there: directory {}: {}", p, dir.string(), reason(errno)));
    if (!S_ISDIR(st.st_mode)) throw output_error(fmt::format("{}: {} is not a directory", p, dir.string()));
    if (output.filename().string().size() + std::strlen(".partial") + 1 > NAME_MAX)
        throw output_error(fmt::format("{}: file name too long (at most {} characters here)", p,
                                       NAME_MAX - std::strlen(".partial") - 1));
    if (::stat(output.c_str(), &st) == 0) {
        if (S_ISDIR(st.st_mode)) throw output_error(fmt::format("{}: is a directory, not a result file", p));
        if (!S_ISREG(st.st_mode))
            throw output_error(
                fmt::format("{}: is not a regular file (a device or pipe cannot hold a result file)", p));
    } else if (errno != ENOENT) { // ELOOP (a symlink loop), ENAMETOOLONG, EACCES, ENOTDIR, a dangling symlink's
        throw output_error(fmt::format("{}: {}", p, reason(errno)));
    } else if (::lstat(output.c_str(), &st) == 0) {
        throw output_error(fmt::format("{}: is a symbolic link to a file that does not exist", p));
    } else if (must_exist) {
        throw output_error(fmt::format("{}: --resume given but the file does not exist", p));
    }
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
        throw output_error(fmt::format("{}: cannot write in directory {}: {}", p, dir.string(), reason(errno)));
    struct statvfs vfs {};
    if (::statvfs(dir.c_str(), &vfs) == 0 && (vfs.f_flag & ST_RDONLY) != 0)
        throw output_error(fmt::format("{}: cannot write in directory {}: {}", p, dir.string(), reason(EROFS)));
}

std::filesystem::path partial_path(const std::filesystem::path& output)
{
    std::string name(1, '.');
    name.append(output.filename().string()).append(".partial");
    return directory_of(output) / name;
}

void register_partial_output(const std::filesystem::path& partial)
{
    const std::string s = partial.string();
    if (s.size() >= g_partial.size()) throw output_error(fmt::format("{}: path too long", s));
    std::memset(g_partial.data(), 0, g_partial.size());
    std::memcpy(g_partial.data(), s.data(), s.size());
}

void publish(const std::filesystem::path& partial, const std::filesystem::path& output)
{
    if (std::rename(partial.c_str(), output.c_str()) != 0)
        throw output_error(fmt::format("{}: cannot move the new file into place: {}", output.string(), reason(errno)));
    g_partial[0] = '\0';
}

void discard_partial_output() noexcept
{
    if (g_partial[0] != '\0') ::unlink(g_partial.data());
}

std::uint64_t available_bytes(const std::filesystem::path& output) noexcept
{
    struct statvfs vfs {};
    if (::statvfs(directory_of(output).c_str(), &vfs) != 0) return 0;
    return static_cast<std::uint64_t>(vfs.f_bavail) * static_cast<std::uint64_t>(vfs.f_frsize);
}

block_reservation reserve_blocks(int fd, std::uint64_t bytes) noexcept
{
    struct stat st {};
    if (::fstat(fd, &st) != 0) return block_reservation::unsupported;
    int rc = 0;
    do {
        rc = ::fallocate(fd, FALLOC_FL_KEEP_SIZE, st.st_size, static_cast<off_t>(bytes));
    } while (rc != 0 && errno == EINTR);
    if (rc == 0) return block_reservation::reserved;
    return errno == ENOSPC || errno == EDQUOT ? block_reservation::no_space : block_reservation::unsupported;
}

void release_reserved_blocks(const std::filesystem::path& path) noexcept
{
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0) (void)::truncate(path.c_str(), st.st_size);
}

} // namespace relmc
