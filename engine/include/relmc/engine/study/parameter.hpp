// Sampled parameters of a study: the catalogue of the numeric inputs that may vary from sample to sample, and the
// description of how one of them varies (fixed value, list, grid, uniform or normal distribution).
//
// Values are SI inside (m, m/s, rad): the study parser converts `_deg` keys to radians once, so a parameter never
// carries degrees. A parameter maps a unit draw u in (0, 1) to its value by its quantile function (inverse CDF), so
// plain random, Latin hypercube and Sobol sampling all go through the same map.
#pragma once

#include "relmc/engine/study/value_domain.hpp"
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/models.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace relmc {

// The sampleable parameters, in canonical order. The order fixes (1) the counter of the random generator
// (parameter index), (2) the Sobol dimension of each distributed parameter (rank among distributed ones),
// (3) the nesting of the factorial sweep (the last swept parameter varies fastest). Never reorder: it would change
// the samples of every existing study with the same seed.
enum class param_id : std::uint8_t {
    a,         //!< [m] chief semi-major axis            ([chief] a_m)
    hp,        //!< [m] chief perigee altitude above R_E ([chief] hp_m, alternative to a_m)
    e,         //!< [-] chief eccentricity               ([chief] e)
    i,         //!< [rad] chief inclination              ([chief] i_deg)
    raan,      //!< [rad] chief right ascension of node  ([chief] raan_deg)
    argp,      //!< [rad] chief argument of perigee      ([chief] argp_deg)
    f,         //!< [rad] chief true anomaly at epoch    ([chief] f_deg)
    x,         //!< [m] deputy radial offset             ([deputy] x_m)
    y,         //!< [m] deputy along-track offset        ([deputy] y_m)
    z,         //!< [m] deputy cross-track offset        ([deputy] z_m)
    vx,        //!< [m/s] deputy radial velocity         ([deputy] vx_mps)
    vy,        //!< [m/s] deputy along-track velocity    ([deputy] vy_mps)
    vz,        //!< [m/s] deputy cross-track velocity    ([deputy] vz_mps)
    rho,       //!< [m] track radius of circle rules     ([deputy] rho_m)
    cd_chief,  //!< [m^2/kg] chief C_D A / m, drag           ([chief] cd_area_over_mass)
    cd_deputy, //!< [m^2/kg] deputy C_D A / m, drag          ([deputy] cd_area_over_mass)
    cr_chief,  //!< [m^2/kg] chief C_R A / m, solar pressure ([chief] cr_area_over_mass)
    cr_deputy, //!< [m^2/kg] deputy C_R A / m                ([deputy] cr_area_over_mass)
};

struct param_info {
    param_id id;
    std::string_view section; //!< study-file section holding the key
    std::string_view key;     //!< key in the study file (unit suffix included)
    std::string_view unit;    //!< SI unit of the parsed value ("m", "m/s", "rad", "-")
    double to_si;             //!< [-] factor from file units to SI (pi/180 for _deg keys, else 1)
    double default_value;     //!< [SI] value when the key is absent
    value_domain domain;      //!< the values a study (or a flag) may give, in the file's units
};

namespace detail {
inline constexpr double domains_inf = std::numeric_limits<double>::infinity();
// The catalogue, one row a param_id in its order (checked below): the key, its units and its domain, declared once.
inline constexpr std::array param_rows = std::to_array<param_info>({
    {param_id::a, "chief", "a_m", "m", 1.0, 0.0, {"semi-major axis", "m", 0.0, domains_inf, true, false, 1e9}},
    {param_id::hp, "chief", "hp_m", "m", 1.0, 0.0, {"perigee altitude", "m", 0.0, domains_inf, true, false, 1e9}},
    {param_id::e, "chief", "e", "-", 1.0, 0.0, {"eccentricity", "", 0.0, 1.0, false, true, domains_inf}},
    {param_id::i, "chief", "i_deg", "rad", deg, 0.0, {"inclination", "deg", 0.0, 180.0, false, false, domains_inf}},
    {param_id::raan,
     "chief",
     "raan_deg",
     "rad",
     deg,
     0.0,
     {"right ascension of the node", "deg", -domains_inf, domains_inf, false, false, 1e6}},
    {param_id::argp,
     "chief",
     "argp_deg",
     "rad",
     deg,
     0.0,
     {"argument of perigee", "deg", -domains_inf, domains_inf, false, false, 1e6}},
    {param_id::f,
     "chief",
     "f_deg",
     "rad",
     deg,
     0.0,
     {"true anomaly", "deg", -domains_inf, domains_inf, false, false, 1e6}},
    {param_id::x, "deputy", "x_m", "m", 1.0, 0.0, {"radial offset", "m", -domains_inf, domains_inf, false, false, 1e8}},
    {param_id::y,
     "deputy",
     "y_m",
     "m",
     1.0,
     0.0,
     {"along-track offset", "m", -domains_inf, domains_inf, false, false, 1e8}},
    {param_id::z,
     "deputy",
     "z_m",
     "m",
     1.0,
     0.0,
     {"cross-track offset", "m", -domains_inf, domains_inf, false, false, 1e8}},
    {param_id::vx,
     "deputy",
     "vx_mps",
     "m/s",
     1.0,
     0.0,
     {"radial velocity", "m/s", -domains_inf, domains_inf, false, false, 1e4}},
    {param_id::vy,
     "deputy",
     "vy_mps",
     "m/s",
     1.0,
     0.0,
     {"along-track velocity", "m/s", -domains_inf, domains_inf, false, false, 1e4}},
    {param_id::vz,
     "deputy",
     "vz_mps",
     "m/s",
     1.0,
     0.0,
     {"cross-track velocity", "m/s", -domains_inf, domains_inf, false, false, 1e4}},
    {param_id::rho, "deputy", "rho_m", "m", 1.0, 0.0, {"track radius", "m", 0.0, domains_inf, true, false, 1e8}},
    {param_id::cd_chief,
     "chief",
     "cd_area_over_mass",
     "m^2/kg",
     1.0,
     0.0,
     {"chief C_D A / m", "m^2/kg", 0.0, domains_inf, false, false, 100.0}},
    {param_id::cd_deputy,
     "deputy",
     "cd_area_over_mass",
     "m^2/kg",
     1.0,
     0.0,
     {"deputy C_D A / m", "m^2/kg", 0.0, domains_inf, false, false, 100.0}},
    {param_id::cr_chief,
     "chief",
     "cr_area_over_mass",
     "m^2/kg",
     1.0,
     0.0,
     {"chief C_R A / m", "m^2/kg", 0.0, domains_inf, false, false, 100.0}},
    {param_id::cr_deputy,
     "deputy",
     "cr_area_over_mass",
     "m^2/kg",
     1.0,
     0.0,
     {"deputy C_R A / m", "m^2/kg", 0.0, domains_inf, false, false, 100.0}},
});
} // namespace detail
inline constexpr std::size_t n_params = detail::param_rows.size();
static_assert(
    [] {
        for (std::size_t k = 0; k < n_params; ++k)
            if (static_cast<std::size_t>(detail::param_rows[k].id) != k) return false;
        return true;
    }(),
    "param_rows must list every param_id once, in its order");

[[nodiscard]] std::span<const param_info> param_catalogue() noexcept;
// The parameter of `section` with study key `key`, or nothing.
[[nodiscard]] std::optional<param_id> param_from_key(std::string_view section, std::string_view key) noexcept;
// The [deputy] parameter that carries a rule's per-sample input: the one whose key is the input's (models.hpp
// rule_inputs). Throws std::logic_error if the catalogue has none (a registry out of step;
// tests/engine/sampling/test_sampling.cpp).
[[nodiscard]] param_id param_of(rule_input q);
[[nodiscard]] const param_info& info(param_id id) noexcept;
[[nodiscard]] constexpr std::size_t index(param_id id) noexcept
{
    return static_cast<std::size_t>(id);
}

enum class param_kind {
    fixed,   //!< one value
    list,    //!< explicit values, swept
    grid,    //!< linear or log grid, expanded into values, swept
    uniform, //!< uniform on [lo, hi]
    normal,  //!< normal(mean, sd), optionally truncated to [lo, hi]
};

// How one parameter varies. All numbers in SI units.
struct parameter {
    param_kind kind = param_kind::fixed;
    bool present = false;       //!< the key was given in the study file
    std::vector<double> values; //!< [SI] fixed: one value; list and grid: the swept values, in order
    double lo = -std::numeric_limits<double>::infinity(); //!< [SI] uniform min / normal truncation bound
    double hi = std::numeric_limits<double>::infinity();  //!< [SI] uniform max / normal truncation bound
    double mean = 0.0;                                    //!< [SI] normal mean
    double sd = 0.0;                                      //!< [SI] normal standard deviation, > 0

    [[nodiscard]] bool swept() const noexcept { return kind == param_kind::list || kind == param_kind::grid; }
    [[nodiscard]] bool random() const noexcept { return kind == param_kind::uniform || kind == param_kind::normal; }
    // Value of a random parameter for the unit draw u in (0, 1): its quantile function. For a normal truncated to
    // [lo, hi] the draw is mapped into [Phi(lo'), Phi(hi')] first, so stratification carries through.
    [[nodiscard]] double quantile(double u) const noexcept;
    // Smallest and largest value the parameter can take (support of a distribution, extremes of a sweep).
    [[nodiscard]] double min_value() const noexcept;
    [[nodiscard]] double max_value() const noexcept;
};

// Standard normal CDF Phi(x) and its inverse. normal_quantile(u) is defined for u in (0, 1); it refines the
// Abramowitz & Stegun 26.2.23 starting value by Halley steps on std::erfc, to a relative error near 1e-15 in u.
[[nodiscard]] double normal_cdf(double x) noexcept;
[[nodiscard]] double normal_quantile(double u) noexcept;

} // namespace relmc
