// The catalogue of models and rules: names, sources and validity domains (relmc models prints it).
#include "relmc/kernels/models.hpp"

namespace relmc {

namespace {

constexpr std::array<model_info, 7> models{{
    {model_id::cw, "cw", "Hill / Clohessy-Wiltshire closed form, Zhang et al. 2002 eq. (11)",
     "circular chief (uses the chief's mean motion), separation << orbit radius"},
    {model_id::zhang_exact, "zhang_exact",
     "Zhang et al. 2002 Theorem 1 / Corollary 1, eqs (6)-(8), with omega_r t in (8a) (erratum 1)",
     "circular chief (R0 = a, omega_r = mean motion); exact two-body motion of the deputy at any separation"},
    {model_id::zhang_first_order, "zhang_first_order",
     "Zhang et al. 2002 Theorem 2, eq. (10): e^2 and Delta_i^2 neglected, omega_f = omega_r",
     "circular chief, deputy with the chief's period (energy matched), small deputy eccentricity"},
    {model_id::lawden_periodic, "lawden_periodic",
     "Hou et al. 2012 eqs (7)-(12): periodic solution of Lawden's equation fitted to the initial positions",
     "any 0 <= e < 1; exact for linearized two-body motion of states on the periodic solution"},
    {model_id::yamanaka_ankersen, "yamanaka_ankersen",
     "Yamanaka & Ankersen, JGCD 25(1) 2002: state transition matrix of the Tschauner-Hempel equations",
     "any 0 <= e < 1, linearized two-body relative motion (error grows as separation^2)"},
    {model_id::koenig_j2, "koenig_j2",
     "Koenig, Guffanti & D'Amico, JGCD 40(7) 2017: J2 state transition matrix of the mean quasi-nonsingular ROE, "
     "with the first-order Brouwer-Lyddane mean elements of Schaub & Junkins App. F",
     "any 0 <= e < 1 under J2; linear in the ROE (error grows as separation^2); i away from 0 and from the critical "
     "63.4 / 116.6 deg"},
    {model_id::gim_alfriend, "gim_alfriend",
     "Gim & Alfriend, JGCD 26(6) 2003: J2 state transition matrix Sigma D Phi_mean D^-1 Sigma^-1 (mean STM of "
     "Koenig et al. 2017, D the Jacobian of the Brouwer-Lyddane map of Schaub & Junkins App. F)",
     "0 < e < 1 under J2; linear in the separation (error grows as separation^2); i away from 0 and from the "
     "critical 63.4 / 116.6 deg"},
}};

// [x, y, z, vx, vy, vz]
constexpr std::array<bool, 6> solves_none{false, false, false, false, false, false};
constexpr std::array<bool, 6> solves_vy{false, false, false, false, true, false};
constexpr std::array<bool, 6> solves_all{true, true, true, true, true, true};
constexpr std::array<bool, 6> solves_vx_vy{false, false, false, true, true, false};
constexpr std::array<bool, 6> solves_v{false, false, false, true, true, true};

constexpr std::array<rule_info, 10> rules{{
    {rule_id::given, "given", "all six components given", "any", solves_none, false},
    {rule_id::cw_no_drift, "cw_no_drift", "Zhang et al. 2002 sec. 3, text after eq. (11): y-rate = -2 n x",
     "circular chief; linear (no along-track drift to first order)", solves_vy, false},
    {rule_id::energy_match, "energy_match",
     "Zhang et al. 2002 Example 1, 4th equation: deputy semi-major axis equals the chief's",
     "any chief; exact two-body period match (along-track rate solved)", solves_vy, false},
    {rule_id::zhang_circle, "zhang_circle",
     "Zhang et al. 2002 Example 1: y0 = 0, vx0 = 0, vz0 = 0, vy0 = omega_r z0, z0 = rho, x0 from energy",
     "circular chief; circular sub-satellite track of radius rho in the y-z plane", solves_all, true},
    {rule_id::hill_circle, "hill_circle",
     "Zhang et al. 2002 Fig. 3 dashed lines (Hill design): x0 = rho/2, vy0 = -n rho, z0 = rho",
     "circular chief, rho << orbit radius", solves_all, true},
    {rule_id::lawden_periodic, "lawden_periodic", "Hou et al. 2012 eq. (11) (eta-bar sign corrected, erratum 2)",
     "any 0 <= e < 1; Delta a = O(rho^2) under two-body motion", solves_vx_vy, false},
    {rule_id::j2_rule1, "j2_rule1",
     "Hou et al. 2012 eq. (28): Delta Omega_dot = 0, Delta(M + omega)_dot = 0, linearized",
     "0 < e < 1 with J2, sin f != 0 (at e sin f = 0 the radial velocity drops out: no solution, NaN); "
     "x-, y-velocities solved (inertial-difference convention)", solves_vx_vy, false},
    {rule_id::j2_rule1_nl, "j2_rule1_nl", "Hou et al. 2012 eqs (29)-(30): eq. (28) with nonlinear compensation",
     "as j2_rule1", solves_vx_vy, false},
    {rule_id::j2_rule2, "j2_rule2", "Hou et al. 2012 eq. (31): eq. (28) plus Delta M_dot = 0",
     "0 < e < 1 with J2, sin f != 0 (singular at e sin f = 0, NaN); all three velocities solved", solves_v, false},
    {rule_id::j2_rule2_nl, "j2_rule2_nl", "Hou et al. 2012 eq. (32): eq. (31) with nonlinear compensation",
     "as j2_rule2", solves_v, false},
}};

} // namespace

std::span<const model_info> model_catalogue() noexcept { return models; }
std::span<const rule_info> rule_catalogue() noexcept { return rules; }

std::optional<model_id> model_from_name(std::string_view name) noexcept
{
    for (const auto& m : models)
        if (m.name == name) return m.id;
    return std::nullopt;
}

std::optional<rule_id> rule_from_name(std::string_view name) noexcept
{
    for (const auto& r : rules)
        if (r.name == name) return r.id;
    return std::nullopt;
}

const model_info& info(model_id id) noexcept { return models[static_cast<std::size_t>(id)]; }
const rule_info& info(rule_id id) noexcept { return rules[static_cast<std::size_t>(id)]; }

} // namespace relmc
