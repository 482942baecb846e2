// The truth's tolerances: each integrator's calibration (tolerances per unit of the study's accuracy, the rounding
// floors) and the per-lane scaling for a lane's orbit and span (truth.hpp truth_tolerances_for, lane_tolerances_for,
// truth_options_for, apply_tolerance_overrides; docs/studies.md, [truth] accuracy).
#include "relmc/engine/truth/truth.hpp"

#include <algorithm>
#include <cmath>

namespace relmc {

namespace {

// Below this the chief's tolerance asks for less than double rounding of |r_C| accumulates over a step (DOP853 and
// CVODE, whose error estimates are their methods' errors).
constexpr double chief_rtol_floor = 1e-16;
// The relative state's floor: ten times the chief's (its rounding is relative to |rho|, the chief's to |r_C|).
constexpr double rel_rtol_floor = 1e-15;

// An integrator's calibration: tolerances per unit of accuracy (calibrated in
// tests/engine/truth/test_truth_accuracy.cpp) and the factor on the rounding floors above.
struct calibration {
    double rel_factor, chief_factor, floor_factor;
};
// The RKN 8(6) controls the error of its 6th-order solution and keeps the 8th-order one, which is far more accurate
// than its tolerance: at equal accuracy its tolerances are 300 times DOP853's, and so are its floors, the tolerances
// at which it reaches DOP853's accuracy at DOP853's floors. (The Hou control study's 1000-revolution segments run at
// the floors: with DOP853's floors the RKN 8(6) took 1.77 s against DOP853's 1.35 s, with these 1.05 s, all three
// with the same impulses to 5 digits.)
constexpr calibration rkn86_calibration{3e1, 3.0, 300.0};
constexpr calibration dop853_calibration{1e-1, 1e-2, 1.0};
constexpr calibration cvode_calibration{1e-3, 1e-5, 1.0};
static_assert(rkn86_calibration.rel_factor / dop853_calibration.rel_factor == rkn86_calibration.floor_factor &&
                  rkn86_calibration.chief_factor / dop853_calibration.chief_factor == rkn86_calibration.floor_factor,
              "the RKN 8(6)'s floors follow its tolerances' ratio to DOP853's");

[[nodiscard]] constexpr const calibration& calibration_of(truth_integrator i) noexcept
{
    switch (i) {
    case truth_integrator::rkn86:
        return rkn86_calibration;
    case truth_integrator::dop853:
        return dop853_calibration;
    case truth_integrator::cvode:
        break;
    }
    return cvode_calibration;
}

} // namespace

truth_tolerances truth_tolerances_for(truth_integrator i, double accuracy) noexcept
{
    const double a = std::clamp(accuracy, 1e-12, 1e-3);
    truth_tolerances t;
    const calibration& k = calibration_of(i);
    t.rtol_floor = rel_rtol_floor * k.floor_factor;
    t.rtol_chief_floor = chief_rtol_floor * k.floor_factor;
    t.rtol = std::max(a * k.rel_factor, t.rtol_floor);
    t.rtol_chief = std::max(a * k.chief_factor, t.rtol_chief_floor);
    t.calibrated_for = i;
    return t;
}

lane_tolerances lane_tolerances_for(const truth_tolerances& tol, const state6& chief0_N, double t_end,
                                    double mu) noexcept
{
    const vec3 r = chief0_N.head<3>(), v = chief0_N.tail<3>();
    const double rn = r.norm(), v2 = v.squaredNorm();
    const double inv_a = 2.0 / rn - v2 / mu;
    const vec3 e_vec = ((v2 / mu - 1.0 / rn) * r - r.dot(v) / mu * v);
    const double e = std::isfinite(e_vec.norm()) ? std::min(e_vec.norm(), 0.9) : 0.9;
    const double period = inv_a > 0.0 ? two_pi / std::sqrt(mu * inv_a * inv_a * inv_a) : t_end;
    const double N = std::isfinite(period) && period > 0.0 ? std::max(1.0, t_end / period) : 1.0;
    const double g = (1.0 + e) / (1.0 - e);
    const double s = N * N * g * g * g;
    return {std::max(tol.rtol / s, tol.rtol_floor), std::max(tol.rtol_chief / s, tol.rtol_chief_floor)};
}

truth_options truth_options_for(double accuracy, truth_integrator i) noexcept
{
    truth_options o;
    o.integrator = i;
    o.tol = truth_tolerances_for(i, accuracy);
    o.cvode_tol = truth_tolerances_for(truth_integrator::cvode, accuracy);
    return o;
}

void apply_tolerance_overrides(truth_options& o, double rtol, double atol_m) noexcept
{
    if (rtol > 0.0) {
        o.tol.rtol_chief *= rtol / o.tol.rtol;
        o.tol.rtol = rtol;
        // The expert's tolerances are taken as they are: floored only where double rounding is the limit.
        o.tol.rtol_floor = rel_rtol_floor;
        o.tol.rtol_chief_floor = chief_rtol_floor;
    }
    if (atol_m > 0.0) {
        o.tol.atol_pos = atol_m;
        o.tol.atol_vel = atol_m * 1e-3;
    }
}

} // namespace relmc
