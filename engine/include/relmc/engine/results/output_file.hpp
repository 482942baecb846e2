// The life cycle of a run's output path, below HDF5: who may write it, where a new file is built, and whether
// the disk can take what comes next.
//
// - output_lock: an exclusive, non-blocking flock(2) on the sidecar file "<realpath of output>.lock" (one lock per
//   file however it is named: through a symlink, a relative path or ".."; hard links are not resolved), taken before
//   anything touches the output (a second run on the same output is refused before it can truncate or open the file).
//   The kernel drops the lock when the process ends, however it ends, so a lock is never stale; the sidecar
//   holds the owner's pid for the message and is removed on release. Acquisition re-checks after locking that
//   the sidecar is still the one on disk (a releasing owner may have unlinked it in between).
// - partial_path(): the temporary name a new file is built under (".<name>.partial" in the same directory, so
//   the final rename(2) is atomic and never crosses file systems). publish() renames it into place; until then
//   a signal handler may discard it with discard_partial_output(), which is async-signal-safe.
// - check_output_path(): the path problems a user can fix (missing directory, a directory, not a regular file,
//   read-only or unwritable directory, name too long), each as one output_error line.
// - available_bytes(): free space for an unprivileged writer in the output's directory (statvfs f_bavail).
// - reserve_blocks(): disk blocks held past the end of an open file (fallocate(2), FALLOC_FL_KEEP_SIZE) before
//   writing into them. HDF5 1.10 does not survive a write that fails for lack of space (its metadata cache is
//   left dirty: H5Fclose crashes or the file's end-of-address is lost), so the writer never lets a write find a
//   full disk: it reserves what the next chunk, checkpoint and flushes can take, and stops cleanly when the
//   reservation fails. Blocks reserved this way are the writer's alone: another process filling the disk takes
//   only what is left. Closing the file returns what was not used (result_writer::close truncates to size).
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace relmc {

// A problem with the output path or its file system that the user can fix (the CLI exits with code 2).
class output_error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// The disk cannot take the next write (the CLI stops the run cleanly; --resume finishes it later).
class disk_space_error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

class output_lock {
  public:
    output_lock() = default;
    // Lock `output`; throws output_error when another process holds it or the sidecar cannot be created.
    [[nodiscard]] static output_lock acquire(const std::filesystem::path& output);
    output_lock(output_lock&& o) noexcept;
    output_lock& operator=(output_lock&& o) noexcept;
    output_lock(const output_lock&) = delete;
    output_lock& operator=(const output_lock&) = delete;
    ~output_lock();
    // Remove the sidecar and drop the lock (idempotent).
    void release() noexcept;
    [[nodiscard]] bool held() const noexcept { return fd_ >= 0; }

  private:
    int fd_ = -1;
    std::filesystem::path sidecar_;
};

// The sidecar output_lock takes for `output`: its resolved path (symlinks followed) with ".lock" appended.
[[nodiscard]] std::filesystem::path lock_path(const std::filesystem::path& output);

// Throws output_error naming what is wrong with `output` as a place to write a result file. `must_exist`:
// --resume (the file must be there); otherwise an existing file must be a regular file.
void check_output_path(const std::filesystem::path& output, bool must_exist);

// The temporary name a new `output` is built under, in the same directory.
[[nodiscard]] std::filesystem::path partial_path(const std::filesystem::path& output);
// Remember `partial` as the file under construction (for discard_partial_output), or forget it (empty path).
void register_partial_output(const std::filesystem::path& partial);
// Rename `partial` onto `output` atomically (replacing an existing file) and forget it. Throws output_error.
void publish(const std::filesystem::path& partial, const std::filesystem::path& output);
// Unlink the registered file under construction, if any. Async-signal-safe (for a second Ctrl-C).
void discard_partial_output() noexcept;

// [bytes] free space an unprivileged process can use in the directory of `output` (0 if it cannot be read).
[[nodiscard]] std::uint64_t available_bytes(const std::filesystem::path& output) noexcept;

enum class block_reservation {
    reserved,    //!< the blocks are allocated: writes up to that far past the end cannot fail for lack of space
    no_space,    //!< the file system has not that much free space
    unsupported, //!< the file system has no fallocate (the caller falls back to available_bytes)
};
// Allocate disk blocks for `bytes` past the current end of the open file `fd`, without changing its size.
[[nodiscard]] block_reservation reserve_blocks(int fd, std::uint64_t bytes) noexcept;
// Give back blocks reserved past the end of `path` (truncate(2) to its own size). Errors are ignored: the blocks
// are then released when the file is next truncated or removed.
void release_reserved_blocks(const std::filesystem::path& path) noexcept;

} // namespace relmc
