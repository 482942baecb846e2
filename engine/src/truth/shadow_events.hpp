// Shadow transitions of the truth's solar radiation pressure as event functions: smooth functions of a lane's chief
// and deputy positions and the Sun's whose zeros are the instants where the shadow function nu of
// relmc/kernels/forces/srp.hpp stops being analytic (full sun -> penumbra -> umbra and back), so that the integrators
// can end a step on each of them (event location, Hairer, Norsett & Wanner, Solving ODEs I, 2nd ed., sec. II.6, "Event
// location"; CVODE's root finding).
//
// Why. nu is continuous but not smooth at the contacts (the occulted area grows as d^(3/2) past the outer contact,
// and likewise at the inner one), and the deputy crosses each contact |rho| / v after the chief (0.13 s for 1 km in
// LEO). The differential radiation pressure of a pair is therefore a pulse as wide as the penumbra crossing (~8 s,
// conical model) or a step pair 0.13 s apart (cylindrical), which steps of ~60 s alias: no stage samples it, so no
// error estimate sees it (measured: 1e-5 of the separation after one day, three integrators disagreeing). A step that
// ends on each contact leaves every step's forces analytic inside, and its error estimate sees the rest.
//
// Functions (one per body and contact; g > 0 outside the shadow region the contact bounds), in the geometry of
// Montenbruck & Gill 2000, sec. 3.4.2 (as kernels/src/forces/force_srp.hpp evaluates it): a = asin(R_sun / |s|), b =
// asin(R_E / |r|), c the angle between -r and s = r_sun - r. With cos c = -r . s / (|r| |s|):
//  - conical, outer contact (c = a + b: penumbra entry / exit):  g = cos a cos b - sin a sin b - cos c;
//  - conical, inner contact (c = b - a: umbra entry / exit):     g = cos a cos b + sin a sin b - cos c;
//  - cylindrical (M&G eq. 3.79), p = r . r_sun / |r_sun|:          g = (|r|^2 - min(p, 0)^2) / R_E^2 - 1
//    (continuous with its first derivative at p = 0, where it equals |r|^2 / R_E^2 - 1 > 0).
// Cosines instead of angles: c is in (0, pi), where cos is monotonic, so the signs are those of c - (a + b) and
// c - (b - a); square roots and divisions only. The chief's functions come first, then the deputy's (r_C + rho).
#pragma once

#include "relmc/engine/study/truth_integrator.hpp"
#include "relmc/kernels/forces/forces.hpp"
#include "relmc/kernels/forces/srp.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace relmc {

inline constexpr std::size_t max_shadow_events = 4; //!< [-] event functions of a lane (conical: 2 contacts x 2 bodies)

// How an integrator passes a contact at t_c, in two steps: one that lands contact_margin / 2 before it, one across it
// to contact_margin / 2 after it. So each step's start, whose force every stage of a step reuses, lies on the side
// of the contact the step is on (at a cylindrical shadow's contact the force jumps).
enum class event_phase : unsigned char { none, land, cross };

// Near a contact of the conical shadow (shadow_events::near_contact) the forces behave as d^(3/2) in the distance d
// from it, the error estimates, built for smooth forces, no longer overstate the error (the RKN 8(6)'s 6th-order
// estimate is then as large as its 8th-order solution's error), and each step near it errs by its whole tolerance:
// the tolerances there are divided by this factor (the RKN 8(6)'s 300 times DOP853's, as its calibration in
// truth_calibration.cpp), floored at the rounding limits (floored_tolerance_factor). Calibrated on the two-body + srp
// day of tests/engine/study/test_truth_forces.cpp, error / separation at accuracy 1e-9: without it RKN 8(6) 1.3e-7,
// DOP853 1.6e-8; DOP853 with 30: 5.9e-10, with 300: 1.8e-11; RKN 8(6) with 1000: 6e-11, with 9000: 2.2e-12. CVODE's
// tolerances reach the floor first (at accuracy 1e-9 the factor is capped at ~4): 1.4e-9, and 4.5e-10 at accuracy
// 1e-12.
[[nodiscard]] constexpr double contact_tolerance_factor(truth_integrator i) noexcept
{
    return i == truth_integrator::rkn86 ? 9000.0 : 300.0;
}
// A factor f [-] on a lane's tolerances rtol, rtol_chief [-] that keeps them at or above the rounding limits (1e-15
// relative state, 1e-16 chief: truth_calibration.cpp), and at least 1.
[[nodiscard]] inline double floored_tolerance_factor(double f, double rtol, double rtol_chief) noexcept
{
    return std::max(1.0, std::min({f, rtol / 1e-15, rtol_chief / 1e-16}));
}

// [s] The window a contact at t [s] is crossed in: wide enough that the landing step, whose end is the contact as
// located on an interpolant (~1e-7 s off at 60 s steps), stays on its side; narrow enough that the step across it
// errs by < 1e-14 m/s (the radiation pressure, ~1e-7 m/s^2, over the window).
[[nodiscard]] inline double contact_margin(double t) noexcept
{
    return 1e-6 + 64.0 * std::numeric_limits<double>::epsilon() * std::abs(t);
}

// The event functions of fm's radiation pressure: none without srp or with shadow = none.
class shadow_events {
  public:
    explicit shadow_events(const force_model& fm) noexcept
    {
        if (!fm.srp || !fm.radiation || fm.radiation->shadow == shadow_model::none) return;
        model_ = *fm.radiation;
        count_ = model_.shadow == shadow_model::conical ? 4 : 2;
    }

    [[nodiscard]] std::size_t count() const noexcept { return count_; } //!< [-] 0, 2 (cylindrical) or 4 (conical)

    // Whether the values g are near a contact of the conical shadow, where the shadow function behaves as d^(3/2)
    // in the distance d from it: within twice the penumbra's width, 2 sin a sin b ~ 0.0087 in cos c (~16 s in LEO),
    // of an outer or inner contact. (The cylindrical shadow is a step: smooth on either side.)
    [[nodiscard]] bool near_contact(const double (&g)[max_shadow_events]) const noexcept
    {
        if (model_.shadow != shadow_model::conical) return false;
        const double w = 4.0 * model_.r_sun / model_.au;
        bool near = false;
        for (std::size_t k = 0; k < count_; ++k) near = near || std::abs(g[k]) < w;
        return near;
    }

    // g[0 .. count()) at the chief's position r_C, the relative position rho and the Sun's r_sun (N axes, m).
    void values(const vec3& r_C, const vec3& rho, const vec3& r_sun, double (&g)[max_shadow_events]) const noexcept
    {
        const std::size_t per_body = count_ / 2;
        body(r_C, r_sun, g);
        body(vec3(r_C + rho), r_sun, g + per_body);
    }

  private:
    srp_model model_{};
    std::size_t count_ = 0;

    void body(const vec3& r, const vec3& r_sun, double* g) const noexcept
    {
        const double r2 = r.squaredNorm(), re2 = model_.r_earth * model_.r_earth;
        if (model_.shadow == shadow_model::cylindrical) {
            const double p = std::min(r.dot(r_sun) / r_sun.norm(), 0.0);
            g[0] = (r2 - p * p) / re2 - 1.0;
            return;
        }
        const vec3 s = r_sun - r;
        const double rn = std::sqrt(r2), sn = s.norm();
        const double sa = model_.r_sun / sn, sb = model_.r_earth / rn;
        const double ca = std::sqrt(1.0 - sa * sa), cb = std::sqrt(1.0 - sb * sb);
        const double cos_c = -r.dot(s) / (rn * sn);
        g[0] = ca * cb - sa * sb - cos_c;
        g[1] = ca * cb + sa * sb - cos_c;
    }
};

} // namespace relmc
