// Helpers on the truth's lanes shared by its sources: the state a lane integrates and the check of its input.
#pragma once

#include "relmc/kernels/core/types.hpp"

#include <cmath>
#include <cstddef>

namespace relmc {

inline constexpr std::size_t nvar = 12; // variables per lane: r_C, v_C, rho, rho_dot (truth.hpp)

// Lane i's six components are all finite.
[[nodiscard]] inline bool finite6(soa_cview v, std::size_t i) noexcept
{
    for (std::size_t j = 0; j < 6; ++j)
        if (!std::isfinite(v.at(j, i))) return false;
    return true;
}

} // namespace relmc
