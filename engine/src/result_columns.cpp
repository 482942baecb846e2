// The column lists of the result file's per-sample tables, generated from their declarations (result_columns.hpp).
#include "relmc/engine/result_columns.hpp"

#include <cstddef>

namespace relmc {

namespace {

#define RELMC_COLUMN_DEF(type, name, fill, units, description)                                                         \
    column_def{#name, units, description, offsetof(RELMC_ROW, name), detail::column_kind<type>()},

#define RELMC_ROW sample_input_row
constexpr column_def input_columns[] = {RELMC_SAMPLE_INPUT_COLUMNS(RELMC_COLUMN_DEF)};
#undef RELMC_ROW
#define RELMC_ROW model_sample_row
constexpr column_def model_columns[] = {RELMC_MODEL_SAMPLE_COLUMNS(RELMC_COLUMN_DEF)};
#undef RELMC_ROW
#define RELMC_ROW truth_sample_row
constexpr column_def truth_columns[] = {RELMC_TRUTH_SAMPLE_COLUMNS(RELMC_COLUMN_DEF)};
#undef RELMC_ROW
#define RELMC_ROW control_sample_row
constexpr column_def control_columns[] = {RELMC_CONTROL_SAMPLE_COLUMNS(RELMC_COLUMN_DEF)};
#undef RELMC_ROW
#define RELMC_ROW control_maneuver_row
constexpr column_def maneuver_columns[] = {RELMC_CONTROL_MANEUVER_COLUMNS(RELMC_COLUMN_DEF)};
#undef RELMC_ROW
#undef RELMC_COLUMN_DEF

// Every byte of a row is a column (or the alignment padding before a double): the column list covers the struct.
template <class Row, std::size_t N> constexpr bool covers(const column_def (&cols)[N])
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
