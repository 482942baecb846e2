// Blocks of truth outputs; see truth_output.hpp.
#include "truth/truth_output.hpp"

#include "relmc/kernels/elements/lvlh.hpp"

#include <limits>

namespace relmc {

truth_output_writer::truth_output_writer(const constants& c, const force_model& fm, truth_batch_result& out,
                                         std::span<const double> spacecraft) noexcept
    : c_(c), perturbations_(fm), out_(out), spacecraft_(spacecraft)
{
    perturbations_.two_body = false;
}

void truth_output_writer::add(double t, const state6& chief_N, const state6& rel_N, std::size_t k,
                              std::size_t lane) noexcept
{
    t_[n_] = t;
    for (std::size_t j = 0; j < 6; ++j) {
        chief_[j][n_] = chief_N[static_cast<Eigen::Index>(j)];
        rel_[j][n_] = rel_N[static_cast<Eigen::Index>(j)];
    }
    k_[n_] = k;
    lane_[n_] = lane;
    if (++n_ == W) flush();
}

void truth_output_writer::flush() noexcept
{
    if (n_ == 0) return;
    // Unused slots repeat slot 0 (finite data, nothing raised that the real slots would not).
    for (std::size_t l = n_; l < W; ++l) {
        t_[l] = t_[0];
        for (std::size_t j = 0; j < 6; ++j) {
            chief_[j][l] = chief_[j][0];
            rel_[j][l] = rel_[j][0];
        }
    }
    // The chiefs' perturbing accelerations: chief positions with a zero relative position (its rows unused).
    // Velocity-dependent forces (drag) get the chiefs' velocities, and coefficient-dependent ones their lanes'.
    double x[6][W] = {}, v[6][W] = {}, sc[spacecraft_rows][W] = {}, acc[6][W];
    for (std::size_t j = 0; j < 3; ++j)
        for (std::size_t l = 0; l < W; ++l) {
            x[j][l] = chief_[j][l];
            v[j][l] = chief_[3 + j][l];
        }
    const std::size_t N = out_.n;
    if (!spacecraft_.empty())
        for (std::size_t r = 0; r < spacecraft_rows; ++r)
            for (std::size_t l = 0; l < W; ++l) sc[r][l] = spacecraft_[r * N + lane_[l < n_ ? l : 0]];
    accelerations_block(c_, perturbations_, t_, x, acc, v, sc);
    double a_C[3][W], rel_w_H[6][W], rel_H[6][W], roll[W];
    for (std::size_t j = 0; j < 3; ++j)
        for (std::size_t l = 0; l < W; ++l) a_C[j][l] = acc[j][l];
    relative_from_inertial_block(chief_, a_C, rel_, rel_w_H, rel_H, roll);
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t l = 0; l < n_; ++l) {
        const std::size_t lane = lane_[l], base = 6 * N * k_[l];
        const bool gone = out_.status[lane] != truth_status::ok && t_[l] > out_.t_stop[lane];
        for (std::size_t j = 0; j < 6; ++j) {
            const std::size_t idx = base + j * N + lane;
            out_.chief_N[idx] = gone ? nan : chief_[j][l];
            out_.rel_N[idx] = gone ? nan : rel_[j][l];
            out_.rel_w_H[idx] = gone ? nan : rel_w_H[j][l];
            out_.rel_H[idx] = gone ? nan : rel_H[j][l];
        }
        out_.roll[N * k_[l] + lane] = gone ? nan : roll[l];
    }
    n_ = 0;
}

} // namespace relmc
