// The truth's integrators by name: the study key `[truth] integrator`, `relmc propagate --integrator` and the
// listings read them from here (truth.hpp runs them).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace relmc {

// Which integrator a propagator uses.
enum class truth_integrator : std::uint8_t {
    rkn86,  //!< the structure-of-arrays RKN 8(6) with per-lane step control (truth_nystrom.hpp): the default
    dop853, //!< DOP853 on the same structure-of-arrays path (truth_nystrom.hpp)
    cvode,  //!< SUNDIALS CVODE Adams, lanes batched into one system: the reference and the fallback
};
//! Every integrator, the default first (study keys, CLI choices and messages list them from here).
inline constexpr std::array<truth_integrator, 3> all_truth_integrators{
    truth_integrator::rkn86, truth_integrator::dop853, truth_integrator::cvode};
[[nodiscard]] std::string_view to_string(truth_integrator i) noexcept;
// The method and its role in words, for listings and output headers.
[[nodiscard]] std::string_view describe(truth_integrator i) noexcept;
// "rkn86", "dop853" or "cvode"; anything else is an empty optional.
[[nodiscard]] std::optional<truth_integrator> truth_integrator_from_string(std::string_view name) noexcept;

} // namespace relmc
