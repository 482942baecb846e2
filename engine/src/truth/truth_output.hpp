// The truth's output at the output times, shared by every integrator (truth_cvode.cpp and truth_nystrom.cpp):
// the chief's and the relative inertial states, and the relative state on the chief's LVLH axes in both velocity
// conventions. One writer, so that the integrators' outputs differ only by their integration error.
#pragma once

#include "relmc/engine/truth/truth.hpp"
#include "relmc/kernels/forces/forces.hpp"

#include <cstddef>
#include <span>

namespace relmc {

// Outputs are collected in blocks of force_block_lanes and converted together: the chiefs' perturbing accelerations
// (the LVLH frame's roll, lvlh.hpp) by accelerations_block, the frames and relative states by
// relative_from_inertial_block, each lane at its own time; a lane's bits depend on its own state and time only, not
// on the block it lands in. add() writes a block when it is full, flush() the rest: call flush() before anything else
// writes these outputs (a re-run of a lane) and before `out` is read. A lane that stopped before t (status not ok,
// t > t_stop at the flush) gets NaN.
class truth_output_writer {
  public:
    // spacecraft: the lanes' coefficients (spacecraft_rows x out.n, forces.hpp), or empty if fm needs none.
    truth_output_writer(const constants& c, const force_model& fm, truth_batch_result& out,
                        std::span<const double> spacecraft = {}) noexcept;
    truth_output_writer(const truth_output_writer&) = delete;
    truth_output_writer& operator=(const truth_output_writer&) = delete;

    // Output k of lane `lane` of out at time t [s] from the chief's inertial state chief_N and the deputy-minus-chief
    // state rel_N (N axes).
    void add(double t, const state6& chief_N, const state6& rel_N, std::size_t k, std::size_t lane) noexcept;
    void flush() noexcept;

  private:
    static constexpr std::size_t W = force_block_lanes;
    const constants& c_;
    force_model perturbations_; // fm without the central term
    truth_batch_result& out_;
    std::span<const double> spacecraft_;
    std::size_t n_ = 0; // outputs pending
    double t_[W] = {};
    double chief_[6][W] = {};
    double rel_[6][W] = {};
    std::size_t k_[W] = {}, lane_[W] = {};
};

} // namespace relmc
