// The column lists of the result file's per-sample tables, generated from their declarations (result_columns.hpp).
#include "relmc/engine/results/result_columns.hpp"

#include <array>
#include <cstddef>

namespace relmc {

namespace {

#define RELMC_COLUMN_DEF(type, name, fill, units, description)                                                         \
    column_def{#name, units, description, offsetof(R, name), detail::column_kind<type>()},
// The column list of table `list` with row struct `row`.
#define RELMC_COLUMNS(row, list)                                                                                       \
    [] {                                                                                                               \
        using R = row;                                                                                                 \
        return std::array{list(RELMC_COLUMN_DEF)};                                                                     \
    }()

constexpr auto input_columns = RELMC_COLUMNS(sample_input_row, RELMC_SAMPLE_INPUT_COLUMNS);
constexpr auto model_columns = RELMC_COLUMNS(model_sample_row, RELMC_MODEL_SAMPLE_COLUMNS);
constexpr auto truth_columns = RELMC_COLUMNS(truth_sample_row, RELMC_TRUTH_SAMPLE_COLUMNS);
constexpr auto control_columns = RELMC_COLUMNS(control_sample_row, RELMC_CONTROL_SAMPLE_COLUMNS);
constexpr auto maneuver_columns = RELMC_COLUMNS(control_maneuver_row, RELMC_CONTROL_MANEUVER_COLUMNS);
#undef RELMC_COLUMNS
#undef RELMC_COLUMN_DEF

// Every byte of a row is a column (or the alignment padding before a double): the column list covers the struct.
template <class Row, std::size_t N> constexpr bool covers(const std::array<column_def, N>& cols)
{
    std::size_t end = 0;
    for (const column_def& c : cols) {
        const std::size_t size = c.type == column_def::kind::i32 ? 4 : 8;
        if (c.offset < end || c.offset > end + 4) return false;
        end = c.offset + size;
    }
    return (end + 7) / 8 * 8 == sizeof(Row);
}
static_assert(covers<sample_input_row>(input_columns));
static_assert(covers<model_sample_row>(model_columns));
static_assert(covers<truth_sample_row>(truth_columns));
static_assert(covers<control_sample_row>(control_columns));
static_assert(covers<control_maneuver_row>(maneuver_columns));
static_assert(std::size(model_columns) == static_cast<std::size_t>(model_column::count));
static_assert(std::size(truth_columns) == static_cast<std::size_t>(truth_column::count));
static_assert(std::size(control_columns) == static_cast<std::size_t>(control_column::count));

} // namespace

std::span<const column_def> sample_input_columns() noexcept
{
    return input_columns;
}
std::span<const column_def> model_sample_columns() noexcept
{
    return model_columns;
}
std::span<const column_def> truth_sample_columns() noexcept
{
    return truth_columns;
}
std::span<const column_def> control_sample_columns() noexcept
{
    return control_columns;
}
std::span<const column_def> control_maneuver_columns() noexcept
{
    return maneuver_columns;
}

} // namespace relmc
