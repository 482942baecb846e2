// relmc merge: the part files of a sharded study (relmc run --shard K/N) joined into one result file.
#include "case_input.hpp"
#include "commands.hpp"

#include "relmc/engine/results/output_file.hpp"
#include "relmc/engine/run/result_merge.hpp"

#include <fmt/core.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace relmc::cli {

namespace {

struct merge_cli_options {
    std::vector<std::string> parts;
    std::string output;
    bool force = false;
    bool other_build = false;
};

} // namespace

void add_merge_command(CLI::App& app)
{
    auto o = std::make_shared<merge_cli_options>();
    auto* cmd = app.add_subcommand(
        "merge", "Join the parts of a sharded study (relmc run --shard K/N) into the file one process writes");
    cmd->add_option("PART", o->parts, "Part files, one per shard 0..N-1, in any order")->required();
    cmd->add_option("--output", o->output, "Result file to write")->required();
    cmd->add_flag("--force", o->force, "Overwrite an existing result file");
    cmd->add_flag("--force-build-mismatch", o->other_build,
                  "Merge parts written by another build of relmc (compiler, flags, RELMC_ARCH, sanitizer: relmc\n"
                  "--version); the joined file then need not match any one build's run bit for bit");
    cmd->footer("Refuses parts of different studies, relmc versions or builds, missing, duplicate or incomplete\n"
                "shards (exit code 2). The joined file has the same bits in every dataset as `relmc run` of the study\n"
                "by the same build. A disk that fills during the merge: exit 1, the incomplete output removed.");
    cmd->callback([o] {
        const std::filesystem::path out(o->output);
        std::vector<std::filesystem::path> parts(o->parts.begin(), o->parts.end());
        output_lock lock;
        try {
            check_output_path(out, false);
            lock = output_lock::acquire(out);
            if (!o->force && std::filesystem::exists(out))
                throw input_error(fmt::format("{}: exists; use --force to overwrite it", out.string()));
            for (const auto& p : parts)
                if (std::filesystem::exists(p) && std::filesystem::equivalent(p, out))
                    throw input_error(fmt::format("{}: is both a part and the output", out.string()));
        } catch (const output_error& e) {
            throw input_error(e.what());
        }
        merge_report rep;
        try {
            rep = merge_result_parts(parts, out, o->force, o->other_build);
        } catch (const merge_error& e) {
            throw input_error(e.what());
        } catch (const disk_space_error&) {
            // The parts are read only; the output holds a part of the merge, which nothing can finish: remove it.
            std::error_code ec;
            std::filesystem::remove(out, ec);
            std::uintmax_t need = 0;
            for (const auto& p : parts) need += std::filesystem::file_size(p, ec);
            fmt::print(stderr,
                       "relmc: {}: the disk filled during the merge; the incomplete output was removed and the parts "
                       "are untouched: free about {:.1f} MB and run the same relmc merge again\n",
                       out.string(), static_cast<double>(need) / 1e6);
            throw command_exit{1};
        }
        lock.release();
        fmt::print("merged {} parts ({} chunks, {} samples) into {}\n", rep.parts, rep.chunks, rep.samples,
                   out.string());
    });
}

} // namespace relmc::cli
