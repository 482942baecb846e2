// Reading a file a user names as input (a study, a gravity coefficient file): only a regular file, at most a given
// size, read to its end with a bound. A device (/dev/zero), a FIFO (whose open would wait for a writer) or a socket
// is refused at once instead of read without end; a file that grows while being read stops at the size it had.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace relmc {

// Why an input file cannot be read, for the caller to put after the file's name: what() is "is not a regular file
// (...)", "is 17825792 bytes; a study file has at most 16777216 (is this one?)", or, when opening or reading failed
// (io()), the system's reason alone ("No such file or directory").
class input_file_error : public std::runtime_error {
  public:
    input_file_error(const std::string& what, bool io) : std::runtime_error(what), io_(io) {}
    [[nodiscard]] bool io() const noexcept { return io_; }

  private:
    bool io_;
};

// The bytes of `path`: a regular file of at most `max_bytes`. `what` names the kind of file in messages ("study
// file"). Throws input_file_error.
[[nodiscard]] std::string read_input_file(const std::filesystem::path& path, std::uintmax_t max_bytes,
                                          const std::string& what);

} // namespace relmc
