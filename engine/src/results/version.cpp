#include "relmc/engine/results/version.hpp"

#include "relmc_commit.hpp" // generated at build time: RELMC_GIT_COMMIT
#include "truth/nystrom_dop853.hpp"
#include "truth/nystrom_rkn86.hpp"

#include <fmt/core.h>

#include <bit>
#include <cstdint>
#include <string>

namespace relmc {

namespace {

// FNV-1a over the bits of every coefficient of a tableau, as this build compiled it (constexpr tableaux are folded
// by the compiler: a different compiler or flag could round one differently).
void hash_method(std::uint64_t& h, const nystrom_method& M) noexcept
{
    auto mix = [&h](std::uint64_t v) {
        for (int b = 0; b < 8; ++b) {
            h ^= (v >> (8 * b)) & 0xffU;
            h *= 0x100000001b3ULL;
        }
    };
    mix(M.m);
    mix(static_cast<std::uint64_t>(M.order));
    mix(M.two_estimates ? 1U : 0U);
    for (std::size_t i = 0; i < nystrom_max_evals; ++i) {
        for (const double* row : {M.c, M.bx, M.bv, M.ex, M.ev, M.ex3, M.ev3}) mix(std::bit_cast<std::uint64_t>(row[i]));
        for (std::size_t k = 0; k < nystrom_max_evals; ++k) {
            mix(std::bit_cast<std::uint64_t>(M.a[i][k]));
            mix(std::bit_cast<std::uint64_t>(M.av[i][k]));
        }
    }
}

} // namespace

std::string_view engine_version() noexcept
{
    return RELMC_VERSION;
}
std::string_view engine_commit() noexcept
{
    return RELMC_GIT_COMMIT;
}

std::string_view engine_build() noexcept
{
    static const std::string build = [] {
        std::uint64_t h = 0xcbf29ce484222325ULL;
        hash_method(h, dop853_method);
        hash_method(h, rkn86_method);
        return fmt::format("{}, integrator tables {:016x}", RELMC_BUILD_ID, h);
    }();
    return build;
}

} // namespace relmc
