// A program of the consumer project (tests/consumer/CMakeLists.txt): uses a kernel (relmc::kernels, through
// relmc::engine) and the engine itself, so it needs the headers, both libraries and their dependencies.
// Check: a Clohessy-Wiltshire no-drift state (vy0 = -2 n x0) is periodic, so after one orbit (t = 2 pi / n) it is back
// where it started up to rounding (the STM entries are O(1) in n t = 2 pi: the residual is ~1e-12 of 100 m).
#include "relmc/engine/results/version.hpp"
#include "relmc/kernels/models/cw.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

int main()
{
    const double n = 1.1e-3; // mean motion [rad/s]: a LEO chief
    relmc::state6 rel0;
    rel0 << 100.0, 0.0, 50.0, 0.0, -2.0 * n * 100.0, 0.1;
    const relmc::state6 rel1 = relmc::cw_propagate(n, rel0, 2.0 * std::numbers::pi / n);
    const double gap_m = (rel1.head<3>() - rel0.head<3>()).norm();
    std::printf("consumer: relmc %.*s, CW no-drift orbit closes to %.3g m\n",
                static_cast<int>(relmc::engine_version().size()), relmc::engine_version().data(), gap_m);
    if (!(gap_m < 1e-6)) return 1;
    std::puts("consumer: ok");
    return 0;
}
