// The chief's LVLH (Hill) frame H and relative states in it.
//
// H: x radial outward (chief position direction), y along-track (z cross x), z along the chief's orbital
// angular momentum. dcm_HN maps inertial (N) components to H components: v_H = dcm_HN * v_N.
//
// Two velocity conventions for a relative state rho = r_D - r_C resolved on H axes:
//  - rotating: v_DC_H = d/dt of the H coordinates of rho (CW, Lawden, Zhang, Yamanaka-Ankersen);
//  - inertial: w_DC_H = dcm_HN * (v_D - v_C), the inertial velocity difference on H axes (Hou eqs 23-33).
// They differ by omega_HN x rho:  w_DC_H = v_DC_H + omega_HN_H x r_DC_H.
// All conversions between them live in this header. relmc defines the rotating-frame rate with the two-body frame
// rate omega_HN_H = (0, 0, |h| / r^2) everywhere, also under perturbations (rules, models, truth output): the
// out-of-plane turn of a perturbed chief's frame (J2 in LEO: ~1e-6 rad/s) is left out, so that all parts of the
// engine convert identically and a rule's inertial velocity is the one integrated.
#pragma once

#include "relmc/kernels/elements.hpp"
#include "relmc/kernels/types.hpp"

namespace relmc {

enum class velocity_frame { rotating, inertial };

struct lvlh_frame {
    mat3 dcm_HN;     //!< [-] inertial -> LVLH rotation
    vec3 omega_HN_H; //!< [rad/s] angular velocity of H relative to N, H components
};

// LVLH frame of a chief with inertial state rv_C_N. a_C_N is the chief's total inertial acceleration; only its
// component normal to the orbit plane matters: it turns H about its x axis at rate r (a . h_hat) / |h|. With the
// default (zero perturbation), omega_HN_H = (0, 0, |h| / r^2), exact for two-body motion.
[[nodiscard]] lvlh_frame lvlh_from_chief(const state6& rv_C_N, const vec3& a_C_N = vec3::Zero()) noexcept;

// Frame of a two-body chief given by elements.
[[nodiscard]] lvlh_frame lvlh_from_elements(const elements& chief, double mu) noexcept;

// omega_HN_H x r_DC_H added to a rotating-frame rate gives the inertial difference, and vice versa.
[[nodiscard]] vec3 inertial_from_rotating_velocity(const vec3& r_DC_H, const vec3& v_DC_H,
                                                   const vec3& omega_HN_H) noexcept;
[[nodiscard]] vec3 rotating_from_inertial_velocity(const vec3& r_DC_H, const vec3& w_DC_H,
                                                   const vec3& omega_HN_H) noexcept;
// Whole relative state [r_DC_H, velocity] from one convention to the other.
[[nodiscard]] state6 convert_velocity(const state6& rel_H, velocity_frame from, velocity_frame to,
                                      const vec3& omega_HN_H) noexcept;

// Relative state of the deputy in the chief's LVLH frame, velocity in the convention asked for.
[[nodiscard]] state6 relative_from_inertial(const state6& rv_C_N, const state6& rv_D_N, const lvlh_frame& frame,
                                            velocity_frame velocity = velocity_frame::rotating) noexcept;
// Deputy inertial state from the chief's and a relative state in the given convention.
[[nodiscard]] state6 inertial_from_relative(const state6& rv_C_N, const state6& rel_H, const lvlh_frame& frame,
                                            velocity_frame velocity = velocity_frame::rotating) noexcept;

} // namespace relmc
