// Least-squares straight line through (x, y), for tests that measure a secular rate from sampled data.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace relmc::test {

struct line_fit {
    double slope = 0.0;        //!< [unit of y / unit of x]
    double intercept = 0.0;    //!< [unit of y] at x = 0
    double max_residual = 0.0; //!< [unit of y] largest |y - line|
};

inline line_fit fit_line(const std::vector<double>& x, const std::vector<double>& y)
{
    const double n = static_cast<double>(x.size());
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
        sx += x[k];
        sy += y[k];
        sxx += x[k] * x[k];
        sxy += x[k] * y[k];
    }
    line_fit f;
    f.slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    f.intercept = (sy - f.slope * sx) / n;
    for (std::size_t k = 0; k < x.size(); ++k)
        f.max_residual = std::max(f.max_residual, std::abs(y[k] - f.intercept - f.slope * x[k]));
    return f;
}

} // namespace relmc::test
