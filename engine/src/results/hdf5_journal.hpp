// A journaling HDF5 file driver: every flush is an atomic checkpoint of the file, whatever kills the process.
//
// Why: HDF5 1.10 updates metadata in place (superblock, B-tree nodes, object headers) and a flush writes them one
// after another, so a process killed inside H5Fflush leaves a file whose superblock, B-trees and headers come from
// different flushes. Measured on the result file's kill test (tests/engine/results/test_result_file.cpp): about 1 kill
// in 4 at load 3 left a file HDF5 refuses to open ("truncated file: eof < stored_eof", or "addr overflow").
//
// How: a POSIX file driver (pread / pwrite, like HDF5's sec2) that splits writes at the committed limit, the end of
// address of the last checkpoint:
//   - bytes at or beyond the limit belong to no object of the checkpointed state, so they are written at once;
//   - bytes below it (metadata rewritten in place, space freed and reused) are held in memory, in order, and reads
//     see them on top of the file.
// At the end of every H5Fflush (the driver's flush callback, the last step of HDF5's flush) and at close, the held
// writes are committed: written as a journal with a checksum and a trailer at the end of the file itself (past
// everything either state references), applied in place, then the journal is spent (its trailer zeroed). A process
// killed before the trailer is written leaves the file at its previous checkpoint (the partial journal is slack past
// the end of address, which HDF5 ignores); killed after it, the next open applies the journal again (its writes are
// idempotent). So the file is always some flush's complete state. The journal lives in the file, not beside it, so
// that it lands in the blocks the result writer reserves past the end (output_file.hpp reserve_blocks: a disk
// filled by another process cannot fail a commit) and follows the file when it is renamed. The file is not shrunk
// while open (the reserved blocks past its end would go with it); close trims it to its end of address.
//
// Recovery runs when the driver opens a file that ends with a complete journal and no other process holds the
// file's lock (a live writer holds it): the journal is applied and spent. Readers that open a file without this
// driver (h5py, MATLAB) see the last checkpoint, except inside the short window in which a commit is being applied;
// opening the file once with relmc finishes such a commit.
//
// Scope: process death (SIGKILL, the OOM killer, a crash). Nothing is fsync'ed, so after a power loss the file is
// as safe as the operating system's write-back makes it.
#pragma once

#include <hdf5.h>

namespace relmc::h5 {

// The driver's identifier, registered with HDF5 on first use (thread-safe).
[[nodiscard]] hid_t journal_driver();

// Select the journaling driver on a file access property list.
void use_journal_driver(hid_t fapl);

// For the tests of recovery (tests/engine/results/test_hdf5_journal.cpp): every later commit in this process ends the
// process with _exit(86) once `journal_bytes` bytes of its journal are written, or once `applied_ops` of its operations
// are applied to the file, as a kill at that moment would.
struct commit_stop {
    long journal_bytes = -1; // [bytes] negative: the whole journal
    long applied_ops = -1;   // negative: every operation
};
void stop_commits_for_test(commit_stop at);

} // namespace relmc::h5
