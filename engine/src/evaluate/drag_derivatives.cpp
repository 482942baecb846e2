// The drag derivatives of the koenig drag models, per lane (drag_derivatives.hpp).
#include "relmc/engine/evaluate/drag_derivatives.hpp"

#include "relmc/kernels/core/elements.hpp"
#include "relmc/kernels/elements/j2_mean_elements.hpp"
#include "relmc/kernels/elements/roe.hpp"
#include "relmc/kernels/forces/atmosphere.hpp"
#include "relmc/kernels/forces/drag.hpp"
#include "relmc/kernels/forces/ephemerides.hpp"
#include "relmc/kernels/forces/epoch.hpp"

#include <Eigen/QR>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace relmc {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// The Sun's direction at t0 for Harris-Priester's bulge (any unit vector for a model that does not read it).
vec3 sun_direction_at_epoch(const force_model& fm)
{
    if (fm.ephemeris) return fm.ephemeris->sun(0.0).normalized();
    return vec3::UnitX();
}

double wrap_pi(double x)
{
    x = std::remainder(x, two_pi);
    return x == -std::numbers::pi ? std::numbers::pi : x;
}

} // namespace

std::array<double, 3> averaged_drag_element_rates(const constants& c, const force_model& fm, const elements& el,
                                                  double b)
{
    if (!fm.drag || !fm.atmosphere || b == 0.0) return {0.0, 0.0, 0.0};
    const vec3 e_sun = sun_direction_at_epoch(fm);
    const vec3 z = vec3::UnitZ();
    double sum_a = 0.0, sum_x = 0.0, sum_y = 0.0;
    for (int k = 0; k < gauss_nodes; ++k) {
        const double E = two_pi * k / gauss_nodes;
        elements at = el;
        at.f = true_from_eccentric(E, el.e);
        // The spacecraft's path: the osculating state of the mean elements at this mean anomaly (near an eccentric
        // orbit's perigee, where the drag acts, J2's short-period terms move the altitude by kilometers).
        const state6 rv = cartesian_from_elements(osculating_from_mean(c, at), c.mu);
        const vec3 r = rv.head<3>(), v = rv.tail<3>();
        const double a_osc = 1.0 / (2.0 / r.norm() - v.squaredNorm() / c.mu);
        const vec3 f = accel_drag(*fm.atmosphere, r, v, e_sun, b);
        const vec3 h = r.cross(v);
        const vec3 e_vec = v.cross(h) / c.mu - r.normalized();
        const vec3 h_dot = r.cross(f);
        const vec3 e_dot = (f.cross(h) + v.cross(h_dot)) / c.mu;
        // The node frame: n = z x h / |z x h|, q = h_hat x n; its rates from Omega_dot and h_hat's rate.
        const vec3 node = z.cross(h).normalized();
        const double hn = h.norm();
        const vec3 h_hat = h / hn;
        const vec3 q = h_hat.cross(node);
        const double raan_dot = (h.x() * h_dot.y() - h.y() * h_dot.x()) / (h.x() * h.x() + h.y() * h.y());
        const vec3 node_dot = raan_dot * z.cross(node);
        const vec3 h_hat_dot = (h_dot - h_hat * h_hat.dot(h_dot)) / hn;
        const vec3 q_dot = h_hat_dot.cross(node) + h_hat.cross(node_dot);
        const double w = 1.0 - el.e * std::cos(E); // dM / dE
        sum_a += w * 2.0 * a_osc * a_osc * v.dot(f) / c.mu;
        sum_x += w * (e_dot.dot(node) + e_vec.dot(node_dot));
        sum_y += w * (e_dot.dot(q) + e_vec.dot(q_dot));
    }
    return {sum_a / gauss_nodes, sum_x / gauss_nodes, sum_y / gauss_nodes};
}

drag_rates gauss_drag_rates(const constants& c, const force_model& fm, const koenig_epoch& ep,
                            const spacecraft_pair& sc)
{
    if (!fm.drag || !fm.atmosphere) return {0.0, 0.0, 0.0};
    // The paths are the mean orbits' (with mean_map = 0 the epoch's elements are osculating: their mean ones).
    const elements& chief = ep.chief_mean;
    const elements deputy = elements_from_roe(chief, ep.roe);
    const auto rc = averaged_drag_element_rates(c, fm, ep.mean_map ? chief : mean_from_osculating(c, chief),
                                                sc.cd_area_over_mass_chief);
    const auto rd = averaged_drag_element_rates(c, fm, ep.mean_map ? deputy : mean_from_osculating(c, deputy),
                                                sc.cd_area_over_mass_deputy);
    // delta a = (a_d - a_c) / a_c: its rate with both a varying.
    const double da_dot = (rd[0] - rc[0]) / chief.a - ep.roe[0] * rc[0] / chief.a;
    const double dx = rd[1] - rc[1], dy = rd[2] - rc[2];
    const double cw = std::cos(chief.argp), sw = std::sin(chief.argp);
    return {da_dot, cw * dx + sw * dy, -sw * dx + cw * dy};
}

drag_rates fit_drag_rates(const constants& c, const koenig_drag_model& dm, const koenig_epoch& ep,
                          std::span<const double> t, std::span<const state6> chief_N, std::span<const state6> deputy_N)
{
    const std::size_t K = t.size(), m = dm.n_inputs;
    drag_rates out{0.0, 0.0, 0.0};
    if (K == 0) return {nan, nan, nan};
    Eigen::MatrixXd S(6 * K, static_cast<Eigen::Index>(m));
    Eigen::VectorXd y(6 * K);
    double sens[18];
    for (std::size_t k = 0; k < K; ++k) {
        if (!chief_N[k].allFinite() || !deputy_N[k].allFinite()) return {nan, nan, nan};
        state6 r = koenig_roe_of_states(c, chief_N[k], deputy_N[k], ep.mean_map) -
                   koenig_j2_stm(c, ep.chief_mean, t[k]) * ep.roe;
        r[1] = wrap_pi(r[1]);
        dm.sensitivity(c, ep.chief_mean, t[k], sens);
        const auto row = static_cast<Eigen::Index>(6 * k);
        for (int j = 0; j < 6; ++j) {
            y[row + j] = r[j];
            for (std::size_t q = 0; q < m; ++q) S(row + j, static_cast<Eigen::Index>(q)) = sens[6 * q + j];
        }
    }
    const Eigen::VectorXd d = S.colPivHouseholderQr().solve(y);
    for (std::size_t q = 0; q < m; ++q) out[q] = d[static_cast<Eigen::Index>(q)];
    return out;
}

std::vector<double> model_lane_inputs(const model_entry& m, std::span<const double> options,
                                      const lane_input_context& ctx)
{
    if (m.needs.empty()) return {};
    const koenig_drag_model* dm = koenig_drag_model_of(m);
    if (dm == nullptr)
        throw std::logic_error("model_lane_inputs: nothing provides the per-lane inputs of " + std::string(m.name));
    const drag_derivatives source = koenig_drag_source(m, options);
    if (source != drag_derivatives::gauss && source != drag_derivatives::fit) return {};
    const bool mean_map = (options.empty() ? m.options[0].default_value : options[0]) != 0.0;
    const std::size_t B = ctx.rel0.n, q_n = m.needs.size();
    std::vector<double> out(q_n * B);
    std::vector<double> t;
    std::vector<state6> chief, deputy;
    for (std::size_t i = 0; i < B; ++i) {
        const elements chief0 = lane_elements(ctx.chief0, i);
        const koenig_epoch ep =
            koenig_epoch_of(ctx.c, chief0, mean_from_osculating(ctx.c, chief0), lane6(ctx.rel0, i), mean_map);
        drag_rates d{nan, nan, nan};
        if (source == drag_derivatives::gauss) {
            d = gauss_drag_rates(ctx.c, ctx.fm, ep, spacecraft_of(ctx.spacecraft, i));
        } else {
            // The lane's output times in the chief's first osculating orbit (the study's grid unit).
            const double period = two_pi / mean_motion(chief0.a, ctx.c.mu);
            const std::vector<double>& lt = ctx.lane_t[i];
            t.clear();
            chief.clear();
            deputy.clear();
            for (std::size_t k = 0; k < lt.size(); ++k) {
                if (!(lt[k] > 0.0) || lt[k] > period * (1.0 + 1e-12)) continue;
                const state6 cN = ctx.truth.lane(ctx.truth.chief_N, k, i);
                t.push_back(lt[k]);
                chief.push_back(cN);
                deputy.push_back(cN + ctx.truth.lane(ctx.truth.rel_N, k, i));
            }
            d = fit_drag_rates(ctx.c, *dm, ep, t, chief, deputy);
        }
        for (std::size_t q = 0; q < q_n; ++q) out[q * B + i] = d[static_cast<std::size_t>(m.needs[q])];
    }
    return out;
}

std::vector<double> lane_inputs_of(const std::vector<double>& inputs, std::size_t B, std::size_t i)
{
    std::vector<double> v;
    if (inputs.empty()) return v;
    for (std::size_t q = 0; q < inputs.size() / B; ++q) v.push_back(inputs[q * B + i]);
    return v;
}

std::vector<double> case_lane_inputs(const model_entry& m, std::span<const double> options, const constants& c,
                                     const force_model& fm, const elements& chief0, const state6& rel0_osculating,
                                     const state6& rel0_rotating, const spacecraft_pair& sc, const truth_options& topt)
{
    const koenig_drag_model* dm = koenig_drag_model_of(m);
    if (m.needs.empty() || dm == nullptr) return {};
    const drag_derivatives source = koenig_drag_source(m, options);
    if (source != drag_derivatives::gauss && source != drag_derivatives::fit) return {};
    // One lane: the batch form on a truth of the chief's first orbit (fit) or none (gauss).
    double chief_soa[6], rel_soa[6], sc_soa[spacecraft_rows];
    set_lane_elements(soa_view{chief_soa, 1}, 0, chief0);
    set_lane6(soa_view{rel_soa, 1}, 0, rel0_osculating);
    const auto rows = rows_of(sc);
    for (std::size_t q = 0; q < spacecraft_rows; ++q) sc_soa[q] = rows[q];
    std::vector<std::vector<double>> lane_t(1);
    truth_batch_result tr;
    if (source == drag_derivatives::fit) {
        const double period = two_pi / mean_motion(chief0.a, c.mu);
        constexpr int points = 32;
        for (int k = 0; k <= points; ++k) lane_t[0].push_back(period * k / points);
        const truth_trajectory tt = truth_propagate(c, fm, chief0, rel0_rotating, lane_t[0], topt, sc);
        tr.resize(1, lane_t[0].size());
        for (std::size_t k = 0; k < lane_t[0].size(); ++k)
            for (std::size_t j = 0; j < 6; ++j) {
                const auto jj = static_cast<Eigen::Index>(j);
                tr.chief_N[6 * k + j] = tt.chief_N[k][jj];
                tr.rel_N[6 * k + j] = tt.rel_N[k][jj];
            }
    }
    const lane_input_context ctx{c,  fm,    soa_cview{chief_soa, 1}, soa_cview{rel_soa, 1}, soa_cview{sc_soa, 1},
                                 tr, lane_t};
    return model_lane_inputs(m, options, ctx);
}

} // namespace relmc
