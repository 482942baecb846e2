// [output] trajectories and trajectories_of (docs/studies.md [output]): the parser's checks, which samples the
// selection keeps (engine/include/relmc/engine/evaluate/trajectory_selection.hpp), that its validity at t = 0 is the
// status evaluate_chunk gives, and that evaluate_chunk keeps exactly the selected samples' trajectories whatever the
// chunks.
#include "relmc/engine/evaluate/trajectory_selection.hpp"

#include "relmc/engine/evaluate/evaluate.hpp"
#include "relmc/engine/sampling/sampling.hpp"
#include "relmc/engine/study/study.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace relmc {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p)
{
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

const fs::path source_dir = RELMC_SOURCE_DIR;

// Text with the whole line that starts with `key` replaced by `line` (which may hold several lines).
std::string with_line(std::string text, std::string_view key, std::string_view line)
{
    std::string needle(1, '\n'); // not "\n" + key: GCC 12's -Wrestrict false positive on that operator+
    needle.append(key);
    const std::size_t at = text.find(needle);
    if (at == std::string::npos) throw std::invalid_argument("no line " + std::string(key));
    const std::size_t end = text.find('\n', at + 1);
    return text.replace(at + 1, end - at - 1, line);
}

// studies/default.toml with `samples` draws a chief case and its `trajectories = 16` line replaced by `output`.
std::string default_study(std::uint64_t samples, std::string_view output)
{
    std::string t = read_text(source_dir / "studies" / "default.toml");
    t = with_line(t, "samples = 512", "samples = " + std::to_string(samples));
    return with_line(t, "trajectories = 16", output);
}

// The study's message for `output` in place of the default study's trajectories line (empty if it parses).
std::string error_of(std::string_view output)
{
    try {
        (void)parse_study_text(default_study(512, output), "studies/x.toml");
    } catch (const study_error& e) {
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
        return e.what();
    }
    return {};
}

TEST(TrajectorySelection, BadValuesGiveOneLineNamingTheKey)
{
    // default.toml's [output] trajectories line is line 50 of the file.
    EXPECT_EQ(error_of("trajectories = 513"),
              "studies/x.toml:50:1: [output] trajectories = 513: trajectories must be <= [study] samples (512): it "
              "is a count per sweep point");
    EXPECT_EQ(error_of("trajectories = -1"),
              "studies/x.toml:50:1: [output] trajectories = -1: trajectories must be >= 0");
    EXPECT_EQ(error_of("trajectories = 16\ntrajectories_of = \"first\""),
              "studies/x.toml:51:1: [output] trajectories_of = \"first\": unknown trajectories_of (expected one of "
              "\"valid\", \"all\")");
    EXPECT_EQ(error_of("trajectories = 16\ntrajectories_of = true"),
              "studies/x.toml:51:1: [output] trajectories_of = true: expected a string");
    EXPECT_EQ(error_of("trajectories = 16\ntrajectories_of = \"all\""), "");
}

// The per-sweep-point counts of a study's selection.
std::vector<std::uint64_t> per_point(const study& st)
{
    return kept_per_sweep_point(st.output.trajectory_samples(), st.sweep_points, st.samples);
}

// The default study: at e = 0 (sweep point 0) every draw is invalid under the J2 rules (they divide by e: status
// invalid_input), so "valid" keeps none there and the first 16 valid draws at e = 0.1; "all" keeps draws 0..15 of
// both.
TEST(TrajectorySelection, DefaultStudyKeepsValidDrawsOfEverySweepPointThatHasThem)
{
    const study st = with_trajectory_selection(parse_study_file(source_dir / "studies" / "default.toml"));
    ASSERT_EQ(st.sweep_points, 2U);
    EXPECT_EQ(st.output.trajectories_of, trajectory_choice::valid);
    EXPECT_EQ(per_point(st), (std::vector<std::uint64_t>{0, 16}));
    const std::vector<std::uint64_t>& kept = st.output.trajectory_samples();
    EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
    // The first 16 valid ones: every draw of sweep point 1 before the last kept one is kept or invalid for a rule.
    for (std::uint64_t i = 512; i <= kept.back(); ++i) {
        const sample_values s = draw_sample(st, i);
        bool valid = true;
        for (const rule_id r : st.rules) valid = valid && valid_at_start(st, r, s);
        EXPECT_EQ(valid, st.output.keeps_trajectory(i)) << "sample " << i;
    }
    const study all = with_trajectory_selection(
        parse_study_text(default_study(512, "trajectories = 16\ntrajectories_of = \"all\""), "x.toml"));
    std::vector<std::uint64_t> first;
    for (std::uint64_t g = 0; g < 2; ++g)
        for (std::uint64_t k = 0; k < 16; ++k) first.push_back(g * 512 + k);
    EXPECT_EQ(all.output.trajectory_samples(), first);
    // A sweep point with fewer draws than asked keeps what it has, and trajectories = samples keeps every draw.
    const study every = with_trajectory_selection(
        parse_study_text(default_study(4, "trajectories = 4\ntrajectories_of = \"all\""), "x.toml"));
    EXPECT_EQ(every.output.trajectory_samples(), (std::vector<std::uint64_t>{0, 1, 2, 3, 4, 5, 6, 7}));
    EXPECT_TRUE(with_trajectory_selection(parse_study_text(default_study(512, "trajectories = 0"), "x.toml"))
                    .output.trajectory_samples()
                    .empty());
}

// The parser leaves the selection to with_trajectory_selection (it initializes every rule: a later stage than
// parsing), and a study that keeps trajectories refuses to be read unselected rather than keep none.
TEST(TrajectorySelection, IsMadeAfterParsingAndAnUnmadeOneIsRefused)
{
    const study parsed = parse_study_text(default_study(48, "trajectories = 4"), "x.toml");
    EXPECT_FALSE(parsed.output.selection.has_value());
    EXPECT_THROW((void)parsed.output.trajectory_samples(), std::logic_error);
    EXPECT_THROW((void)parsed.output.keeps_trajectory(48), std::logic_error);
    EXPECT_THROW((void)trajectory_flags(parsed, 0, 48), std::logic_error);
    const study made = with_trajectory_selection(parsed);
    EXPECT_EQ(made.output.trajectory_samples(), select_trajectory_samples(parsed));
    EXPECT_EQ(made.output.trajectory_samples().size(), 4U); // sweep point 1 (e = 0.1); none valid at e = 0
    // No trajectories asked: nothing to select, and the parsed study reads as made.
    const study none = parse_study_text(default_study(48, "trajectories = 0"), "x.toml");
    EXPECT_TRUE(none.output.trajectory_samples().empty());
}

// valid_at_start under each rule is what evaluate_chunk's truth rows say before the integration does: not
// invalid_input, not unbound. On the default study (J2 rules at e = 0: invalid_input) and on a study with escaping
// and impacting deputies (an impact is decided by the integration: such samples are valid at t = 0).
TEST(TrajectorySelection, ValidityAtStartIsTheStatusEvaluateChunkGives)
{
    const std::vector<study> studies{
        with_trajectory_selection(parse_study_text(default_study(48, "trajectories = 16"), "default48.toml")),
        with_trajectory_selection(
            parse_study_file(source_dir / "tests" / "data" / "studies" / "e2e" / "invalid_samples.toml"))};
    std::array<std::size_t, 8> seen{};
    for (const study& st : studies) {
        truth_propagator prop(st.consts, study_forces(st), study_truth_options(st));
        const chunk_result res = evaluate_chunk(st, 0, st.total_samples, prop);
        for (std::size_t r = 0; r < st.rules.size(); ++r)
            for (std::uint64_t i = 0; i < st.total_samples; ++i) {
                const sample_status status = res.rule_rows[r][i].status;
                ++seen.at(static_cast<std::size_t>(status));
                const bool valid = status != sample_status::invalid_input && status != sample_status::unbound;
                EXPECT_EQ(valid_at_start(st, st.rules[r], res.samples[i]), valid)
                    << st.name << " rule " << st.rules[r]->name << " sample " << i << " status "
                    << static_cast<int>(status);
            }
    }
    // The comparison met every status it is about.
    EXPECT_GT(seen[static_cast<std::size_t>(sample_status::ok)], 0U);
    EXPECT_GT(seen[static_cast<std::size_t>(sample_status::impact)], 0U);
    EXPECT_GT(seen[static_cast<std::size_t>(sample_status::invalid_input)], 0U);
    EXPECT_GT(seen[static_cast<std::size_t>(sample_status::unbound)], 0U);
}

// evaluate_chunk keeps the trajectories of exactly the selected samples of its range, in order, whatever the chunk
// boundaries (the selection is the study's, not the chunk's).
TEST(TrajectorySelection, EvaluateChunkKeepsTheSelectedSamplesWhateverTheChunks)
{
    const study st =
        with_trajectory_selection(parse_study_text(default_study(24, "trajectories = 5"), "default24.toml"));
    ASSERT_EQ(per_point(st), (std::vector<std::uint64_t>{0, 5}));
    truth_propagator prop(st.consts, study_forces(st), study_truth_options(st));
    for (const std::uint64_t chunk : {16U, 48U, 7U}) {
        std::vector<std::uint64_t> kept;
        for (std::uint64_t first = 0; first < st.total_samples; first += chunk) {
            const chunk_result res = evaluate_chunk(st, first, std::min(chunk, st.total_samples - first), prop);
            for (std::size_t r = 0; r < st.rules.size(); ++r) {
                std::vector<std::uint64_t> of_rule;
                for (const sample_trajectory& t : res.trajectories[r]) {
                    of_rule.push_back(t.sample);
                    // J2 rules at e = 0.1 too: the stored states are finite (every kept sample is valid at t = 0
                    // and none of these impacts).
                    for (const state6& x : t.truth) EXPECT_TRUE(x.allFinite()) << st.rules[r]->name << " " << t.sample;
                }
                if (r == 0) {
                    kept.insert(kept.end(), of_rule.begin(), of_rule.end());
                } else { // every rule keeps the same samples
                    const auto n = static_cast<std::ptrdiff_t>(of_rule.size());
                    EXPECT_EQ(of_rule, std::vector<std::uint64_t>(kept.end() - n, kept.end()));
                }
            }
        }
        EXPECT_EQ(kept, st.output.trajectory_samples()) << "chunks of " << chunk;
    }
}

} // namespace
} // namespace relmc
