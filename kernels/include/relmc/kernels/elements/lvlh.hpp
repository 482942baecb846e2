// The chief's LVLH (Hill) frame H and relative states in it.
//
// H: x radial outward (chief position direction), y along-track (z cross x), z along the chief's orbital
// angular momentum. dcm_HN maps inertial (N) components to H components: v_H = dcm_HN * v_N.
//
// Angular velocity of H. For a chief at r with velocity v, h = r x v, and inertial acceleration a_C:
//   omega_HN_H = (r (a_C . h_hat) / |h|, 0, |h| / r^2).
// z: the turn of r in the orbit plane. x: the roll of the orbit plane about r, driven by the part of the chief's
// acceleration normal to the plane (dh/dt = r x a_C); the central term is radial and adds nothing, so only the
// perturbing acceleration a_p (J2, Moon) rolls the frame (J2 in LEO: up to ~2e-6 rad/s). y is zero: r stays in the
// plane by definition. This is the frame's true rate, exact under any forces.
//
// Three velocity conventions for a relative state rho = r_D - r_C resolved on H axes:
//  - rotating:   v_DC_H = d/dt of the H coordinates of rho, with the true rate above (omega_x from the forces).
//                The convention at relmc's boundaries: study inputs with velocity = "rotating", truth outputs
//                (truth_batch_result::rel_H, HDF5 v_DC_H of truth, rel0 columns), relmc init / propagate.
//  - osculating: the rotating-frame rate of the chief's osculating two-body orbit, omega = (0, 0, |h| / r^2): d/dt of
//                the H coordinates if the forces were two-body from now on. The convention of every model and rule
//                kernel (models.hpp): they are two-body theories, and their frame is the osculating orbit's. The
//                engine hands them the deputy's true inertial relative state expressed this way, so a model starts
//                from the exact relative orbit and a rule's inertial design (J2 rules, energy match) is what the
//                truth integrates. Under two-body forces it equals `rotating`.
//  - inertial:   w_DC_H = dcm_HN * (v_D - v_C), the inertial velocity difference on H axes (Hou eqs 23-33).
// Each pair differs by a cross product with rho: w = v_rot + omega x rho = v_osc + (0, 0, omega_z) x rho, so
// v_osc - v_rot = (omega_x, 0, 0) x rho = (0, -omega_x z, omega_x y).
// All conversions between them live in this header (convert_velocity); lvlh_from_chief(c, fm, t, rv) gives the
// frame with its true rate for a force model, lvlh_from_chief(rv) the two-body rate (omega_x = 0).
#pragma once

#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/core/types.hpp"
#include "relmc/kernels/forces/forces.hpp"

namespace relmc {

enum class velocity_frame { rotating, inertial, osculating };

struct lvlh_frame {
    mat3 dcm_HN;     //!< [-] inertial -> LVLH rotation
    vec3 omega_HN_H; //!< [rad/s] angular velocity of H relative to N, H components
};

// LVLH frame of a chief with inertial state rv_C_N. a_C_N is the chief's inertial acceleration (total or perturbing
// alone: only its component normal to the orbit plane enters, and the central term has none). With the default
// (zero), omega_HN_H = (0, 0, |h| / r^2), the two-body rate.
[[nodiscard]] lvlh_frame lvlh_from_chief(const state6& rv_C_N, const vec3& a_C_N = vec3::Zero()) noexcept;

// LVLH frame with its true rate for a chief moving under the forces fm at time t [s since epoch]:
// lvlh_from_chief(rv_C_N, perturbing_acceleration(c, fm, t, r_C_N, v_C_N, sc)), sc the spacecraft coefficients
// (the chief's enter; drag's and srp's part of the roll). Two-body forces give omega_x = 0 exactly.
[[nodiscard]] lvlh_frame lvlh_from_chief(const constants& c, const force_model& fm, double t, const state6& rv_C_N,
                                         const spacecraft_pair& sc = {}) noexcept;

// omega_x of lvlh_from_chief(rv_C_N, a_C_N) alone [rad/s]: the roll r (a_C_N . h) / |h|^2, without forming the axes
// (equal to it to rounding).
[[nodiscard]] double roll_rate(const state6& rv_C_N, const vec3& a_C_N) noexcept;

// Frame of a two-body chief given by elements.
[[nodiscard]] lvlh_frame lvlh_from_elements(const elements& chief, double mu) noexcept;

// omega_HN_H x r_DC_H added to a rotating-frame rate gives the inertial difference.
[[nodiscard]] vec3 inertial_from_rotating_velocity(const vec3& r_DC_H, const vec3& v_DC_H,
                                                   const vec3& omega_HN_H) noexcept;
// Whole relative state [r_DC_H, velocity] from one convention to another, omega_HN_H the frame's true rate
// (the osculating rate is its z component alone). The velocity changes by (Omega_from - Omega_to) x r_DC_H with
// Omega = omega_HN_H (rotating), (0, 0, omega_z) (osculating), 0 (inertial); the difference of the two rates is
// formed first, so rotating <-> osculating changes nothing, bit for bit, when omega_x = 0.
[[nodiscard]] state6 convert_velocity(const state6& rel_H, velocity_frame from, velocity_frame to,
                                      const vec3& omega_HN_H) noexcept;

// A rotating-frame relative state x (rotating: its frame's true rate) read in a frame whose roll rate is smaller by
// d_omega_x [rad/s], both frames' z rate the chief's |h| / r^2: v + (d_omega_x, 0, 0) x rho, i.e.
// (vy - d_omega_x z, vz + d_omega_x y). With d_omega_x = omega_x it is convert_velocity(x, rotating, osculating,
// omega_HN_H); d_omega_x = 0 changes no bit. Inline: evaluate_chunk calls it per sample and output time.
[[nodiscard]] inline state6 in_frame_with_less_roll(state6 x, double d_omega_x) noexcept
{
    x[4] -= d_omega_x * x[2];
    x[5] += d_omega_x * x[1];
    return x;
}

// Relative state of the deputy in the chief's LVLH frame, velocity in the convention asked for.
[[nodiscard]] state6 relative_from_inertial(const state6& rv_C_N, const state6& rv_D_N, const lvlh_frame& frame,
                                            velocity_frame velocity = velocity_frame::rotating) noexcept;
// Deputy inertial state from the chief's and a relative state in the given convention.
[[nodiscard]] state6 inertial_from_relative(const state6& rv_C_N, const state6& rel_H, const lvlh_frame& frame,
                                            velocity_frame velocity = velocity_frame::rotating) noexcept;

// Block form for the truth's outputs (force_block_lanes lanes, each row one component over the lanes): from the
// chiefs' inertial states chief_N, their perturbing accelerations a_C_N (J2, Moon: the frame's roll) and the
// deputy-minus-chief states rel_N (N axes), the relative states on the LVLH axes with the inertial difference velocity
// (rel_w_H, as relative_from_inertial(..., velocity_frame::inertial)) and with the rotating-frame rate of the true
// frame rate (rel_H, as relative_from_inertial(..., velocity_frame::rotating) with lvlh_from_chief(rv_C_N, a_C_N)),
// and that frame's roll omega_x (the one rel_H's velocity holds; roll_rate to rounding, 0 where a_C_N is).
// One 16-lane vector expression: a lane's bits depend on its own data only; equal to the scalar forms to rounding.
void relative_from_inertial_block(const double (&chief_N)[6][force_block_lanes],
                                  const double (&a_C_N)[3][force_block_lanes],
                                  const double (&rel_N)[6][force_block_lanes], double (&rel_w_H)[6][force_block_lanes],
                                  double (&rel_H)[6][force_block_lanes], double (&omega_x)[force_block_lanes]) noexcept;

} // namespace relmc
