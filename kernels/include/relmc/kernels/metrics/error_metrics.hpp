// Per-sample error summaries of a model against truth on a time grid: the maximum, the RMS over the grid points
// and the final value of an error series (e.g. |rho_model(t_k) - rho_truth(t_k)| in m), and the same divided by
// a normalizing length (the initial separation) for the dimensionless form.
#pragma once

#include <span>

namespace relmc {

struct error_summary {
    double max = 0;   //!< largest error on the grid (unit of the series)
    double rms = 0;   //!< sqrt(mean of squared errors over the grid points)
    double final = 0; //!< error at the last grid point
};

// Summary of a series; NaN anywhere in it makes every field NaN (a failed sample must not look good).
[[nodiscard]] error_summary summarize_errors(std::span<const double> err) noexcept;

// Each field divided by `scale` (NaN when scale is zero).
[[nodiscard]] error_summary normalized(const error_summary& s, double scale) noexcept;

} // namespace relmc
