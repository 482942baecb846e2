// Common value types of relmc.
//
// Relative states are 6-vectors [x, y, z, vx, vy, vz] in the chief's LVLH (Hill) frame: x radial outward,
// y along-track, z along the chief's orbital angular momentum; metres and metres per second. Unless a name
// says otherwise, the velocity of a relative state is the rotating-frame rate (d/dt of the LVLH coordinates).
//
// Batch data are structure-of-arrays, component-major: component j of lane i sits at index j * n + i.
#pragma once

// GCC 12.2 (Debian 12) raises false -Wmaybe-uninitialized (GCC bug 105593: the self-initialized result of
// _mm512_undefined_pd) and -Warray-bounds (vector loads on Eigen paths not taken for small fixed-size matrices) in
// its AVX-512 intrinsics when Eigen's packet code is inlined into relmc's under -march=native or x86-64-v4. The
// pragmas cover only the code of Eigen's headers and the intrinsics they include, not relmc's.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <Eigen/Dense>
#pragma GCC diagnostic pop

#include <cstddef>
#include <span>

namespace relmc {

using vec3 = Eigen::Vector3d;
using mat3 = Eigen::Matrix3d;
using state6 = Eigen::Matrix<double, 6, 1>;
using mat6 = Eigen::Matrix<double, 6, 6>;

// Read-only structure-of-arrays view: `components` rows of `n` lanes each, component-major.
struct soa_cview {
    std::span<const double> data; //!< [-] components * n values
    std::size_t n = 0;            //!< [-] number of lanes

    [[nodiscard]] const double* comp(std::size_t j) const noexcept { return data.data() + j * n; }
    [[nodiscard]] double at(std::size_t j, std::size_t i) const noexcept { return data[j * n + i]; }
};

// Writable structure-of-arrays view, same layout as soa_cview.
struct soa_view {
    std::span<double> data; //!< [-] components * n values
    std::size_t n = 0;      //!< [-] number of lanes

    [[nodiscard]] double* comp(std::size_t j) const noexcept { return data.data() + j * n; }
    [[nodiscard]] double& at(std::size_t j, std::size_t i) const noexcept { return data[j * n + i]; }
    [[nodiscard]] operator soa_cview() const noexcept { return {data, n}; } // NOLINT(google-explicit-constructor)
};

// Lane i of a 6-component structure-of-arrays view as a state6.
[[nodiscard]] inline state6 lane6(const soa_cview& v, std::size_t i) noexcept
{
    state6 s;
    for (std::size_t j = 0; j < 6; ++j) s[static_cast<Eigen::Index>(j)] = v.at(j, i);
    return s;
}

// Store a state6 into lane i of a 6-component structure-of-arrays view.
inline void set_lane6(const soa_view& v, std::size_t i, const state6& s) noexcept
{
    for (std::size_t j = 0; j < 6; ++j) v.at(j, i) = s[static_cast<Eigen::Index>(j)];
}

} // namespace relmc
