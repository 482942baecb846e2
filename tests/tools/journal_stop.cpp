// Leaves a result file as a writer killed inside a commit leaves it (engine/src/results/hdf5_journal.hpp): opens
// FILE through the journaling driver, writes the root string attribute NAME = VALUE and flushes with commits set to
// end the process once the journal is complete and before any of it is applied (exit code 86). The file then holds
// its previous checkpoint for a reader without the driver (h5py) and the new state for the next open through it:
// the case relmc.open must finish before h5py reads (tests/py/test_relmc_module.py).
//   journal_stop FILE NAME VALUE
#include "relmc/engine/results/hdf5_file.hpp"
#include "results/hdf5_journal.hpp"

#include <fmt/core.h>

int main(int argc, char** argv)
{
    namespace h5 = relmc::h5;
    if (argc != 4) {
        fmt::print(stderr, "usage: journal_stop FILE NAME VALUE\n");
        return 2;
    }
    h5::file f = h5::open_file(argv[1], true);
    h5::write_attribute(f.id(), argv[2], argv[3]);
    h5::stop_commits_for_test({.journal_bytes = -1, .applied_ops = 0});
    h5::flush(f);
    fmt::print(stderr, "journal_stop: the commit was not stopped\n");
    return 1;
}
