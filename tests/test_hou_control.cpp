#include "relmc/engine/hou_control.hpp"
#include "relmc/engine/truth.hpp"
#include "relmc/kernels/constants.hpp"
#include "relmc/kernels/elements.hpp"
#include "relmc/kernels/j2_rules.hpp"
#include "relmc/kernels/lvlh.hpp"

#include <gtest/gtest.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>

using namespace relmc;

TEST(hou_control, explore)
{
    const elements chief{1.3156e7, 0.5, 88.0 * deg, 0.0, 30.0 * deg, 30.0 * deg};
    const constants c = hou2012;
    state6 s;
    s << 6378.1363, 6378.1363, 6378.1363, 0, 0, 0;
    state6 w = j2_solve(c, chief, s, j2_rule_kind::rule2, 1);
    const state6 rel0 = convert_velocity(w, velocity_frame::inertial, velocity_frame::rotating,
                                         lvlh_from_elements(chief, c.mu).omega_HN_H);
    const char* e = std::getenv("X_REVS");
    const std::size_t R = e ? std::atoi(e) : 200;
    const std::size_t K = std::getenv("X_K") ? std::atoi(std::getenv("X_K")) : 50;
    const std::size_t P = std::getenv("X_P") ? std::atoi(std::getenv("X_P")) : 32;
    const double rtol = std::getenv("X_RTOL") ? std::atof(std::getenv("X_RTOL")) : 1e-12;
    const bool moon = std::getenv("X_MOON") != nullptr;
    const bool apply = std::getenv("X_FREE") == nullptr;
    force_model fm;
    fm.j2 = true;
    fm.moon = moon;
    truth_options o;
    o.tol.rtol = rtol;
    o.tol.rtol_chief = rtol;
    o.tol.atol_pos = 1e-6;
    o.tol.atol_vel = 1e-9;
    truth_propagator prop(c, fm, o);
    const double T = two_pi / mean_motion(chief.a, c.mu);
    std::vector<double> t(R * P + 1);
    for (std::size_t k = 0; k < t.size(); ++k) t[k] = T * static_cast<double>(k) / static_cast<double>(P);
    truth_batch_result out;
    out.resize(1, t.size());
    control_record rec;
    hou_control_settings set;
    set.every_revs = K;
    set.apply = apply;
    set.f_control = chief.f;
    const auto t0 = std::chrono::steady_clock::now();
    propagate_with_control(prop, set, chief, rel0, t, T, P, out, 0, rec);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("R %zu K %zu P %zu rtol %g: %.2f s, steps %ld, status %d, dv_total %.6g m/s\n", R, K, P, rtol, secs,
                out.stats.steps, (int)rec.status, rec.dv_total);
    for (const auto& m : rec.maneuvers)
        std::printf("  #%d t/T %.4f f %.10f dv (%.4e %.4e %.4e) |%.4e| cond %.3e rates (%.4e %.4e %.4e) N %d w0 %d\n",
                    m.index, m.t / T, m.chief_f / deg, m.dv_H.x(), m.dv_H.y(), m.dv_H.z(), m.dv, m.condition,
                    m.drift_rates.x(), m.drift_rates.y(), m.drift_rates.z(), m.revolutions, m.first_window);
    std::printf("  final rates (%.4e %.4e %.4e) N %d\n", rec.final_drift_rates.x(), rec.final_drift_rates.y(),
                rec.final_drift_rates.z(), rec.final_revolutions);
    for (std::size_t wi = 0; wi < R; wi += R / 10)
        std::printf("  w %zu avg (%.6e %.6e %.6e)\n", wi, rec.revolution_averages[wi].x(),
                    rec.revolution_averages[wi].y(), rec.revolution_averages[wi].z());
}
