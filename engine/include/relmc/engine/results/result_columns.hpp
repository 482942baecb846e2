// The columns of the result file's per-sample tables, each declared once: C++ type, name, fill value, units,
// description. Everything else derives from the list of a table (RELMC_*_COLUMNS below):
//  - the row struct (`model_sample_row`, ...), one member per column, in column order;
//  - the table's column list (`model_sample_columns()`: name, units, description, byte offset, kind), from which
//    result_file.cpp builds the HDF5 compound types, the fill row and the per-column units attribute;
//  - the column indices (`model_column::pos_err_max`, ...) that name a column's statistics in a table_statistics;
//  - the summary table of a table (one row per f64 column, from the table's merged table_statistics).
// Adding a column to a table is one line in its list (plus the line that fills it in result_sink.cpp).
//
// How a column is computed: every f64 column of a table with a status column feeds one scalar_accumulator of its
// table's table_statistics (result_statistics.hpp), over the rows with status 0; the integer columns feed none.
//
// Units: SI ("1" = dimensionless), drift rates per revolution of the chief (rad/rev, m/rev); the file's `units`
// attribute of a table lists them in column order. A quantity has one unit in every table
// (tests/engine/results/test_sample_columns.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <type_traits>

namespace relmc {

// Reserved status codes of the sample tables; the runner's own codes (sample_status.hpp) are >= 0 with 0 = ok.
inline constexpr std::int32_t sample_status_ok = 0;
inline constexpr std::int32_t sample_status_not_computed = -1; //!< fill value: the row's chunk is not written

inline constexpr std::uint64_t no_sample_index = std::numeric_limits<std::uint64_t>::max(); //!< fill value

// One column of a per-sample table: name, unit, description, byte offset in the row struct and kind.
struct column_def {
    const char* name;
    const char* units;
    const char* description;
    std::size_t offset;
    enum class kind { u64, i32, f64 } type;
};

namespace detail {
template <class T> constexpr column_def::kind column_kind() noexcept
{
    static_assert(std::is_same_v<T, std::uint64_t> || std::is_same_v<T, std::int32_t> || std::is_same_v<T, double>);
    if constexpr (std::is_same_v<T, std::uint64_t>) return column_def::kind::u64;
    if constexpr (std::is_same_v<T, std::int32_t>) return column_def::kind::i32;
    return column_def::kind::f64;
}
} // namespace detail

// X(type, name, fill, units, description)

// Per sample, shared by every rule (/samples): the inputs the sampler drew, so that a sample can be re-run, binned or
// plotted from the file alone. Columns named as the study keys hold the study's units (degrees for _deg keys).
#define RELMC_SAMPLE_INPUT_COLUMNS(X)                                                                                  \
    X(std::uint64_t, sample_index, no_sample_index, "1", "global sample index i")                                      \
    X(std::uint64_t, sweep_point, 0, "1", "g = i div samples: row of /sweep/points")                                   \
    X(std::uint64_t, draw, 0, "1", "k = i mod samples")                                                                \
    X(double, a_m, 0, "m", "chief osculating semi-major axis at t = 0")                                                \
    X(double, hp_m, 0, "m", "chief perigee altitude a (1 - e) - R_E")                                                  \
    X(double, e, 0, "1", "chief eccentricity")                                                                         \
    X(double, i_deg, 0, "deg", "chief inclination")                                                                    \
    X(double, raan_deg, 0, "deg", "chief right ascension of the ascending node")                                       \
    X(double, argp_deg, 0, "deg", "chief argument of perigee")                                                         \
    X(double, f_deg, 0, "deg", "chief true anomaly at t = 0")                                                          \
    X(double, i_rad, 0, "rad", "chief inclination")                                                                    \
    X(double, raan_rad, 0, "rad", "chief right ascension of the ascending node")                                       \
    X(double, argp_rad, 0, "rad", "chief argument of perigee")                                                         \
    X(double, f_rad, 0, "rad", "chief true anomaly at t = 0")                                                          \
    X(double, period, 0, "s", "chief two-body period 2 pi sqrt(a^3 / mu): scale of an orbit time grid")                \
    X(double, x_m, 0, "m", "deputy LVLH position x as drawn (before any rule)")                                        \
    X(double, y_m, 0, "m", "deputy LVLH position y as drawn")                                                          \
    X(double, z_m, 0, "m", "deputy LVLH position z as drawn")                                                          \
    X(double, vx_mps, 0, "m/s", "deputy LVLH velocity x as drawn, in the study's convention (deputy_velocity)")        \
    X(double, vy_mps, 0, "m/s", "deputy LVLH velocity y as drawn")                                                     \
    X(double, vz_mps, 0, "m/s", "deputy LVLH velocity z as drawn")                                                     \
    X(double, vx_rot, 0, "m/s", "the drawn velocity x as a rotating-frame rate")                                       \
    X(double, vy_rot, 0, "m/s", "the drawn velocity y as a rotating-frame rate")                                       \
    X(double, vz_rot, 0, "m/s", "the drawn velocity z as a rotating-frame rate")                                       \
    X(double, vx_w, 0, "m/s", "the drawn velocity x as an inertial difference on LVLH axes")                           \
    X(double, vy_w, 0, "m/s", "the drawn velocity y as an inertial difference on LVLH axes")                           \
    X(double, vz_w, 0, "m/s", "the drawn velocity z as an inertial difference on LVLH axes")                           \
    X(double, rho_m, 0, "m", "track radius of the circle rules (0 when the study does not give it)")                   \
    X(double, cd_area_over_mass_chief, 0, "m^2/kg", "chief C_D A / m (the drag force's; 0 when not given)")            \
    X(double, cd_area_over_mass_deputy, 0, "m^2/kg", "deputy C_D A / m")                                               \
    X(double, cr_area_over_mass_chief, 0, "m^2/kg", "chief C_R A / m (solar radiation pressure's; 0 when not given)")  \
    X(double, cr_area_over_mass_deputy, 0, "m^2/kg", "deputy C_R A / m")

// Per sample, per (rule, model): prediction error against truth over the time grid.
#define RELMC_MODEL_SAMPLE_COLUMNS(X)                                                                                  \
    X(std::uint64_t, sample_index, no_sample_index, "1", "global sample index")                                        \
    X(std::int32_t, status, sample_status_not_computed, "1",                                                           \
      "status of the sample for this model, 0 = ok: the truth's, or 5 outside the model's domain, 6 not finite")       \
    X(double, pos_err_max, 0, "m", "max over the grid of |r_model - r_truth|")                                         \
    X(double, pos_err_rms, 0, "m", "RMS over the grid of |r_model - r_truth|")                                         \
    X(double, pos_err_final, 0, "m", "|r_model - r_truth| at the last grid point")                                     \
    X(double, pos_err_norm_max, 0, "1", "pos_err_max divided by the initial separation |rho_0|")                       \
    X(double, pos_err_norm_rms, 0, "1", "pos_err_rms divided by |rho_0|")                                              \
    X(double, pos_err_norm_final, 0, "1", "pos_err_final divided by |rho_0|")                                          \
    X(double, vel_err_max, 0, "m/s", "max over the grid of |v_model - v_truth|, model's velocity convention")          \
    X(double, vel_err_rms, 0, "m/s", "RMS over the grid of |v_model - v_truth|")                                       \
    X(double, vel_err_final, 0, "m/s", "|v_model - v_truth| at the last grid point")                                   \
    X(double, vel_err_norm_max, 0, "1/s", "vel_err_max divided by |rho_0|")                                            \
    X(double, vel_err_norm_rms, 0, "1/s", "vel_err_rms divided by |rho_0|")                                            \
    X(double, vel_err_norm_final, 0, "1/s", "vel_err_final divided by |rho_0|")

// Per sample, per rule: the initialized state and the truth outcome, including formation drift (Hou eqs 34-35).
#define RELMC_TRUTH_SAMPLE_COLUMNS(X)                                                                                  \
    X(std::uint64_t, sample_index, no_sample_index, "1", "global sample index")                                        \
    X(std::int32_t, status, sample_status_not_computed, "1", "truth status, 0 = ok")                                   \
    X(std::int32_t, revolutions, 0, "1", "complete revolutions on the grid used for the drift rates")                  \
    X(double, t_stop, 0, "s", "time the truth integration reached")                                                    \
    X(double, x0, 0, "m", "initial relative position, LVLH x (radial)")                                                \
    X(double, y0, 0, "m", "initial relative position, LVLH y (along-track)")                                           \
    X(double, z0, 0, "m", "initial relative position, LVLH z (orbit normal)")                                          \
    X(double, vx0, 0, "m/s", "initial relative velocity x, rotating-frame rate")                                       \
    X(double, vy0, 0, "m/s", "initial relative velocity y, rotating-frame rate")                                       \
    X(double, vz0, 0, "m/s", "initial relative velocity z, rotating-frame rate")                                       \
    X(double, vx0_w, 0, "m/s", "initial relative velocity x, inertial difference on LVLH axes")                        \
    X(double, vy0_w, 0, "m/s", "initial relative velocity y, inertial difference on LVLH axes")                        \
    X(double, vz0_w, 0, "m/s", "initial relative velocity z, inertial difference on LVLH axes")                        \
    X(double, separation0, 0, "m", "|rho_0|")                                                                          \
    X(double, d_raan_first, 0, "rad", "revolution-averaged Omega_D - Omega_C, first revolution")                       \
    X(double, d_raan_rate, 0, "rad/rev", "drift rate of the revolution-averaged Omega_D - Omega_C")                    \
    X(double, d_arglat_first, 0, "rad", "revolution-averaged (M + omega)_D - (M + omega)_C, first revolution")         \
    X(double, d_arglat_rate, 0, "rad/rev", "drift rate of the revolution-averaged (M + omega)_D - (M + omega)_C")      \
    X(double, d_mean_anomaly_first, 0, "rad", "revolution-averaged M_D - M_C, first revolution")                       \
    X(double, d_mean_anomaly_rate, 0, "rad/rev", "drift rate of the revolution-averaged M_D - M_C")                    \
    X(double, along_track_rate, 0, "m/rev", "drift of the revolution-averaged along-track coordinate")                 \
    X(double, max_separation_rate, 0, "m/rev", "growth of the per-revolution maximum of |rho|")

// Studies with [control] (Hou sec. 4 loose control, hou_control.hpp) only: per sample, per rule, the outcome of
// the control loop (/control/<rule>/samples).
#define RELMC_CONTROL_SAMPLE_COLUMNS(X)                                                                                \
    X(std::uint64_t, sample_index, no_sample_index, "1", "global sample index")                                        \
    X(std::int32_t, status, sample_status_not_computed, "1", "truth status of the controlled run, 0 = ok")             \
    X(std::int32_t, maneuvers, 0, "1", "impulses applied")                                                             \
    X(std::int32_t, final_revolutions, 0, "1", "N of eq. (35) of the final drift estimate")                            \
    X(double, dv_total, 0, "m/s", "sum of |dv| over the applied impulses")                                             \
    X(double, final_d_raan_rate, 0, "rad/rev", "Delta_1 over the segment after the last maneuver")                     \
    X(double, final_d_arglat_rate, 0, "rad/rev", "Delta_2 over the segment after the last maneuver")                   \
    X(double, final_d_mean_anomaly_rate, 0, "rad/rev", "Delta_3 over the segment after the last maneuver")

// One maneuver slot j of one sample (/control/<rule>/maneuvers, row sample * J + j). No summary.
#define RELMC_CONTROL_MANEUVER_COLUMNS(X)                                                                              \
    X(std::uint64_t, sample_index, no_sample_index, "1", "global sample index")                                        \
    X(std::int32_t, maneuver, -1, "1", "slot j, 0-based")                                                              \
    X(std::int32_t, status, sample_status_not_computed, "1", "0 applied, 1 singular, 2 recorded only, 3 none")         \
    X(std::int32_t, revolutions, 0, "1", "N of eq. (35) of the drift estimate")                                        \
    X(std::int32_t, first_window, 0, "1", "first revolution window of the estimate")                                   \
    X(double, t, 0, "s", "time of the impulse (control point)")                                                        \
    X(double, revolution, 0, "orbit", "t / T, T the chief's two-body period at epoch")                                 \
    X(double, chief_f, 0, "rad", "chief osculating true anomaly at t")                                                 \
    X(double, dv_x, 0, "m/s", "impulse, LVLH x (radial)")                                                              \
    X(double, dv_y, 0, "m/s", "impulse, LVLH y (along-track)")                                                         \
    X(double, dv_z, 0, "m/s", "impulse, LVLH z (orbit normal)")                                                        \
    X(double, dv, 0, "m/s", "|dv|")                                                                                    \
    X(double, condition, 0, "1", "condition number of the 3x3 of eq. (33)")                                            \
    X(double, d_raan_rate, 0, "rad/rev", "Delta_1 estimated before the maneuver")                                      \
    X(double, d_arglat_rate, 0, "rad/rev", "Delta_2 estimated before the maneuver")                                    \
    X(double, d_mean_anomaly_rate, 0, "rad/rev", "Delta_3 estimated before the maneuver")

#define RELMC_COLUMN_MEMBER(type, name, fill, units, description) type name = fill;
#define RELMC_COLUMN_INDEX(type, name, fill, units, description) name,

// The row struct, the column indices and the column list of one table, from its X list.
#define RELMC_DECLARE_TABLE(row, index, list)                                                                          \
    struct row {                                                                                                       \
        list(RELMC_COLUMN_MEMBER)                                                                                      \
    };                                                                                                                 \
    enum class index : std::size_t { list(RELMC_COLUMN_INDEX) count };

RELMC_DECLARE_TABLE(sample_input_row, input_column, RELMC_SAMPLE_INPUT_COLUMNS)
RELMC_DECLARE_TABLE(model_sample_row, model_column, RELMC_MODEL_SAMPLE_COLUMNS)
RELMC_DECLARE_TABLE(truth_sample_row, truth_column, RELMC_TRUTH_SAMPLE_COLUMNS)
RELMC_DECLARE_TABLE(control_sample_row, control_column, RELMC_CONTROL_SAMPLE_COLUMNS)
RELMC_DECLARE_TABLE(control_maneuver_row, maneuver_column, RELMC_CONTROL_MANEUVER_COLUMNS)

#undef RELMC_DECLARE_TABLE
#undef RELMC_COLUMN_INDEX
#undef RELMC_COLUMN_MEMBER

// The column lists, in column order (what the HDF5 compound types, fill rows, units and summaries are built from).
[[nodiscard]] std::span<const column_def> sample_input_columns() noexcept;
[[nodiscard]] std::span<const column_def> model_sample_columns() noexcept;
[[nodiscard]] std::span<const column_def> truth_sample_columns() noexcept;
[[nodiscard]] std::span<const column_def> control_sample_columns() noexcept;
[[nodiscard]] std::span<const column_def> control_maneuver_columns() noexcept;

// The declaration of one column, by its index.
[[nodiscard]] inline const column_def& column(input_column c) noexcept
{
    return sample_input_columns()[static_cast<std::size_t>(c)];
}
[[nodiscard]] inline const column_def& column(model_column c) noexcept
{
    return model_sample_columns()[static_cast<std::size_t>(c)];
}
[[nodiscard]] inline const column_def& column(truth_column c) noexcept
{
    return truth_sample_columns()[static_cast<std::size_t>(c)];
}
[[nodiscard]] inline const column_def& column(control_column c) noexcept
{
    return control_sample_columns()[static_cast<std::size_t>(c)];
}
[[nodiscard]] inline const column_def& column(maneuver_column c) noexcept
{
    return control_maneuver_columns()[static_cast<std::size_t>(c)];
}

// The column list of a row struct (templates over the tables: fill rows, statistics).
template <class Row> [[nodiscard]] std::span<const column_def> columns_of() noexcept;
template <> inline std::span<const column_def> columns_of<sample_input_row>() noexcept
{
    return sample_input_columns();
}
template <> inline std::span<const column_def> columns_of<model_sample_row>() noexcept
{
    return model_sample_columns();
}
template <> inline std::span<const column_def> columns_of<truth_sample_row>() noexcept
{
    return truth_sample_columns();
}
template <> inline std::span<const column_def> columns_of<control_sample_row>() noexcept
{
    return control_sample_columns();
}
template <> inline std::span<const column_def> columns_of<control_maneuver_row>() noexcept
{
    return control_maneuver_columns();
}

} // namespace relmc
