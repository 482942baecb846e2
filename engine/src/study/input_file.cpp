// Bounded reads of input files; see input_file.hpp.
#include "relmc/engine/study/input_file.hpp"

#include <fmt/core.h>

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace relmc {

std::string read_input_file(const std::filesystem::path& path, std::uintmax_t max_bytes, const std::string& what)
{
    // O_NONBLOCK: opening a FIFO without a writer would otherwise wait for one.
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) throw input_file_error(std::strerror(errno), true);
    struct fd_closer {
        int fd;
        ~fd_closer() { ::close(fd); }
    } closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) != 0) throw input_file_error(std::strerror(errno), true);
    if (S_ISDIR(st.st_mode)) throw input_file_error(fmt::format("is a directory, not a {}", what), false);
    if (!S_ISREG(st.st_mode))
        throw input_file_error(fmt::format("is not a regular file (a device, pipe or socket is not a {})", what),
                               false);
    if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
        throw input_file_error(
            fmt::format("is {} bytes; a {} has at most {} (is this one?)", st.st_size, what, max_bytes), false);
    std::string bytes(static_cast<std::size_t>(st.st_size), '\0');
    std::size_t have = 0;
    while (have < bytes.size()) {
        const ssize_t n = ::read(fd, bytes.data() + have, bytes.size() - have);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) throw input_file_error(std::strerror(errno), true);
        if (n == 0) break; // shrank while being read
        have += static_cast<std::size_t>(n);
    }
    bytes.resize(have);
    return bytes;
}

} // namespace relmc
