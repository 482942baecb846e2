#include "relmc/kernels/forces/atmosphere.hpp"

#include "forces/atmosphere_lanes.hpp"

#include <cmath>

namespace relmc {

namespace {

// Montenbruck & Gill 2000, Table 3.8 (Harris-Priester coefficients, mean solar activity): altitude [km], antapex
// density rho_m and apex density rho_M [kg/m^3] (the book prints g/km^3 = 1e-12 kg/m^3).
struct hp_row {
    double h_km, rho_min, rho_max;
};
constexpr hp_row hp_rows[harris_priester_table::n_nodes] = {
    {100, 4.974e-07, 4.974e-07}, {120, 2.490e-08, 2.490e-08},  {130, 8.377e-09, 8.710e-09}, {140, 3.899e-09, 4.059e-09},
    {150, 2.122e-09, 2.215e-09}, {160, 1.263e-09, 1.344e-09},  {170, 8.008e-10, 8.758e-10}, {180, 5.283e-10, 6.010e-10},
    {190, 3.617e-10, 4.297e-10}, {200, 2.557e-10, 3.162e-10},  {210, 1.839e-10, 2.396e-10}, {220, 1.341e-10, 1.853e-10},
    {230, 9.949e-11, 1.455e-10}, {240, 7.488e-11, 1.157e-10},  {250, 5.709e-11, 9.308e-11}, {260, 4.403e-11, 7.555e-11},
    {270, 3.430e-11, 6.182e-11}, {280, 2.697e-11, 5.095e-11},  {290, 2.139e-11, 4.226e-11}, {300, 1.708e-11, 3.526e-11},
    {320, 1.099e-11, 2.511e-11}, {340, 7.214e-12, 1.819e-11},  {360, 4.824e-12, 1.337e-11}, {380, 3.274e-12, 9.955e-12},
    {400, 2.249e-12, 7.492e-12}, {420, 1.558e-12, 5.684e-12},  {440, 1.091e-12, 4.355e-12}, {460, 7.701e-13, 3.362e-12},
    {480, 5.474e-13, 2.612e-12}, {500, 3.916e-13, 2.042e-12},  {520, 2.819e-13, 1.605e-12}, {540, 2.042e-13, 1.267e-12},
    {560, 1.488e-13, 1.005e-12}, {580, 1.092e-13, 7.997e-13},  {600, 8.070e-14, 6.390e-13}, {620, 6.012e-14, 5.123e-13},
    {640, 4.519e-14, 4.121e-13}, {660, 3.430e-14, 3.325e-13},  {680, 2.632e-14, 2.691e-13}, {700, 2.043e-14, 2.185e-13},
    {720, 1.607e-14, 1.779e-13}, {740, 1.281e-14, 1.452e-13},  {760, 1.036e-14, 1.190e-13}, {780, 8.496e-15, 9.776e-14},
    {800, 7.069e-15, 8.059e-14}, {840, 4.680e-15, 5.741e-14},  {880, 3.200e-15, 4.210e-14}, {920, 2.210e-15, 3.130e-14},
    {960, 1.560e-15, 2.360e-14}, {1000, 1.150e-15, 1.810e-14},
};

harris_priester_table make_table() noexcept
{
    harris_priester_table t{};
    constexpr std::size_t n = harris_priester_table::n_nodes;
    for (std::size_t i = 0; i < n; ++i) {
        t.h[i] = 1.0e3 * hp_rows[i].h_km;
        t.rho_min[i] = hp_rows[i].rho_min;
        t.rho_max[i] = hp_rows[i].rho_max;
    }
    for (std::size_t i = 0; i + 1 < n; ++i) {
        t.inv_h_min[i] = std::log(t.rho_min[i] / t.rho_min[i + 1]) / (t.h[i + 1] - t.h[i]);
        t.inv_h_max[i] = std::log(t.rho_max[i] / t.rho_max[i + 1]) / (t.h[i + 1] - t.h[i]);
    }
    std::size_t seg = 0;
    for (std::size_t c = 0; c < harris_priester_table::n_cells; ++c) {
        const double lo_km = 100.0 + 10.0 * static_cast<double>(c);
        while (seg + 2 < n && hp_rows[seg + 1].h_km <= lo_km) ++seg;
        t.cell_segment[c] = static_cast<unsigned char>(seg);
    }
    return t;
}

} // namespace

const harris_priester_table& harris_priester_mean() noexcept
{
    static const harris_priester_table table = make_table();
    return table;
}

double altitude(const atmosphere_model& m, const vec3& r_N) noexcept
{
    const double r = r_N.norm();
    const double w = r_N.z() * r_N.z() / (r * r);
    return r - m.r_ref * (1.0 - m.flattening * w);
}

double density(const atmosphere_model& m, const vec3& r_N, const vec3& e_sun_N) noexcept
{
    const double rc[3] = {r_N.x(), r_N.y(), r_N.z()}, rh[3] = {0.0, 0.0, 0.0};
    const double es[3] = {e_sun_N.x(), e_sun_N.y(), e_sun_N.z()};
    return density_lanes<double>(m, rc, rh, es).rho_C;
}

} // namespace relmc
