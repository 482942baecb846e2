// DOP853 on structure-of-arrays chunks with per-lane step control; see truth_dop853.hpp.
#include "truth_dop853.hpp"

#include "truth_output.hpp"

#include "relmc/kernels/forces.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <utility>

namespace relmc {

namespace {

constexpr std::size_t W = dop853_chunk_lanes;
constexpr std::size_t nvar = 12;

// ---- the DOP853 tableau (Hairer's dop853.f, as published): nodes c, stage matrix a, 8th-order weights b, the
// 3rd-order weights bhh of the second error estimate (e3 = b - bhh) and the 5th-order error weights e5. The last node
// c = 1 with weights b is the new point, so f(t + h, y_new) is the next step's first stage (12 evaluations a step).
// Checked when written: every row of a sums to its c, sum b = sum bhh = 1, sum e5 = 0, b . c^k = 1 / (k + 1) for
// k <= 7, all to < 1e-27 in exact rational arithmetic on the decimal strings.
inline constexpr double dop_c[12] = {0.0,
                                     0.526001519587677318785587544488e-01,
                                     0.789002279381515978178381316732e-01,
                                     0.118350341907227396726757197510,
                                     0.281649658092772603273242802490,
                                     0.333333333333333333333333333333,
                                     0.25,
                                     0.307692307692307692307692307692,
                                     0.651282051282051282051282051282,
                                     0.6,
                                     0.857142857142857142857142857142,
                                     1.0};
inline constexpr double dop_a[12][12] = {
    {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {5.26001519587677318785587544488e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {1.97250569845378994544595329183e-2, 5.91751709536136983633785987549e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
     0.0, 0.0},
    {2.95875854768068491816892993775e-2, 0.0, 8.87627564304205475450678981324e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
     0.0, 0.0},
    {2.41365134159266685502369798665e-1, 0.0, -8.84549479328286085344864962717e-1, 9.24834003261792003115737966543e-1,
     0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {3.7037037037037037037037037037e-2, 0.0, 0.0, 1.70828608729473871279604482173e-1,
     1.25467687566822425016691814123e-1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {3.7109375e-2, 0.0, 0.0, 1.70252211019544039314978060272e-1, 6.02165389804559606850219397283e-2, -1.7578125e-2, 0.0,
     0.0, 0.0, 0.0, 0.0, 0.0},
    {3.70920001185047927108779319836e-2, 0.0, 0.0, 1.70383925712239993810214054705e-1,
     1.07262030446373284651809199168e-1, -1.53194377486244017527936158236e-2, 8.27378916381402288758473766002e-3, 0.0,
     0.0, 0.0, 0.0, 0.0},
    {6.24110958716075717114429577812e-1, 0.0, 0.0, -3.36089262944694129406857109825,
     -8.68219346841726006818189891453e-1, 2.75920996994467083049415600797e1, 2.01540675504778934086186788979e1,
     -4.34898841810699588477366255144e1, 0.0, 0.0, 0.0, 0.0},
    {4.77662536438264365890433908527e-1, 0.0, 0.0, -2.48811461997166764192642586468,
     -5.90290826836842996371446475743e-1, 2.12300514481811942347288949897e1, 1.52792336328824235832596922938e1,
     -3.32882109689848629194453265587e1, -2.03312017085086261358222928593e-2, 0.0, 0.0, 0.0},
    {-9.3714243008598732571704021658e-1, 0.0, 0.0, 5.18637242884406370830023853209, 1.09143734899672957818500254654,
     -8.14978701074692612513997267357, -1.85200656599969598641566180701e1, 2.27394870993505042818970056734e1,
     2.49360555267965238987089396762, -3.0467644718982195003823669022, 0.0, 0.0},
    {2.27331014751653820792359768449, 0.0, 0.0, -1.05344954667372501984066689879e1, -2.00087205822486249909675718444,
     -1.79589318631187989172765950534e1, 2.79488845294199600508499808837e1, -2.85899827713502369474065508674,
     -8.87285693353062954433549289258, 1.23605671757943030647266201528e1, 6.43392746015763530355970484046e-1, 0.0},
};
inline constexpr double dop_b[12] = {5.42937341165687622380535766363e-2,
                                     0.0,
                                     0.0,
                                     0.0,
                                     0.0,
                                     4.45031289275240888144113950566,
                                     1.89151789931450038304281599044,
                                     -5.8012039600105847814672114227,
                                     3.1116436695781989440891606237e-1,
                                     -1.52160949662516078556178806805e-1,
                                     2.01365400804030348374776537501e-1,
                                     4.47106157277725905176885569043e-2};
inline constexpr double dop_bhh[12] = {
    0.244094488188976377952755905512,   0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.733846688281611857341361741547, 0.0, 0.0,
    0.220588235294117647058823529412e-1};
inline constexpr double dop_e5[12] = {0.1312004499419488073250102996e-1,
                                      0.0,
                                      0.0,
                                      0.0,
                                      0.0,
                                      -0.1225156446376204440720569753e1,
                                      -0.4957589496572501915214079952,
                                      0.1664377182454986536961530415e1,
                                      -0.3503288487499736816886487290,
                                      0.3341791187130174790297318841,
                                      0.8192320648511571246570742613e-1,
                                      -0.2235530786388629525884427845e-1};

// ---- the same method in Runge-Kutta-Nystrom form. The forces depend on positions only, so for the position-type
// variables (r_C, rho: y' = velocity) the stage values need no stage velocities: with V_j = v + h sum_k a_jk F_k,
//     y_S = r + h sum_j a_Sj V_j = r + h (c_S v + h sum_k (A^2)_Sk F_k)          (sum_j a_Sj = c_S),
//     r_new = r + h (v + h sum_k (b A)_k F_k),   v_new = v + h sum_k b_k F_k,
// and the position parts of the error estimates, sum_j e_j V_j = h sum_k (e A)_k F_k since sum_j e_j = 0 for both
// error weight vectors. This is DOP853 itself (the same numbers up to rounding), with stage sums over the 6
// accelerations instead of the 12 derivatives. The products are formed at compile time in long double.
struct rkn_tableau {
    double a2[12][12] = {}; //!< A^2: stage positions
    double bA[12] = {};     //!< b A: new position
    double e5A[12] = {};    //!< e5 A: 5th-order error of the positions
    double e3[12] = {};     //!< b - bhh: 3rd-order error of the velocities
    double e3A[12] = {};    //!< (b - bhh) A: 3rd-order error of the positions
};

constexpr rkn_tableau make_rkn_tableau() noexcept
{
    rkn_tableau t;
    for (std::size_t k = 0; k < 12; ++k) {
        long double e5A = 0.0L, e3A = 0.0L;
        for (std::size_t j = 0; j < 12; ++j) {
            const long double a = dop_a[j][k];
            e5A += static_cast<long double>(dop_e5[j]) * a;
            e3A += (static_cast<long double>(dop_b[j]) - dop_bhh[j]) * a;
        }
        // DOP853 satisfies sum_j b_j a_jk = b_k (1 - c_k) (checked below): the exact form keeps b's zeros.
        t.bA[k] = static_cast<double>(static_cast<long double>(dop_b[k]) * (1.0L - dop_c[k]));
        t.e5A[k] = static_cast<double>(e5A);
        t.e3A[k] = static_cast<double>(e3A);
        t.e3[k] = static_cast<double>(static_cast<long double>(dop_b[k]) - dop_bhh[k]);
        for (std::size_t s = 0; s < 12; ++s) {
            long double a2 = 0.0L;
            for (std::size_t j = 0; j < 12; ++j)
                a2 += static_cast<long double>(dop_a[s][j]) * static_cast<long double>(dop_a[j][k]);
            t.a2[s][k] = static_cast<double>(a2);
        }
    }
    return t;
}
inline constexpr rkn_tableau rkn = make_rkn_tableau();

// Checks of the derived weights against conditions DOP853 satisfies: sum_k (A^2)_Sk = (A c)_S = c_S^2 / 2 for every
// stage but the second (DOP853's simplifying assumption; the second stage has A c = 0), b A = b (1 - c) column by
// column, sum (b A) = b . c = 1/2, (b A) . c = 1/6, and the error weights e A sum to e . c = 0 (both estimates are
// exact for low-order polynomials). Tolerance 1e-13: the tableau's entries (up to 44 in size) rounded to double; a
// wrong index or coefficient breaks a condition by far more.
constexpr bool rkn_conditions_hold() noexcept
{
    auto near = [](long double x, long double y) { return (x > y ? x - y : y - x) < 1e-13L; };
    bool ok = true;
    for (std::size_t k = 0; k < 12; ++k) {
        long double bA = 0.0L;
        for (std::size_t j = 0; j < 12; ++j) bA += static_cast<long double>(dop_b[j]) * dop_a[j][k];
        ok = ok && near(bA, rkn.bA[k]);
    }
    for (std::size_t s = 0; s < 12; ++s) {
        long double sum = 0.0L;
        for (std::size_t k = 0; k < 12; ++k) sum += rkn.a2[s][k];
        ok = ok && near(sum, s == 1 ? 0.0L : 0.5L * dop_c[s] * dop_c[s]);
    }
    long double sb = 0.0L, sbc = 0.0L, s5 = 0.0L, s3 = 0.0L;
    for (std::size_t k = 0; k < 12; ++k) {
        sb += rkn.bA[k];
        sbc += static_cast<long double>(rkn.bA[k]) * dop_c[k];
        s5 += rkn.e5A[k];
        s3 += rkn.e3A[k];
    }
    return ok && near(sb, 0.5L) && near(sbc, 1.0L / 6.0L) && near(s5, 0.0L) && near(s3, 0.0L);
}
static_assert(rkn_conditions_hold(), "DOP853 in Nystrom form: the derived weights break an order condition");

// Rows of a state: chief position 0..2, chief velocity 3..5, relative position 6..8, relative velocity 9..11; the
// accelerations F of a stage: chief 0..2, deputy minus chief 3..5. Position-type variable p = 3 b + j (body b: 0
// chief, 1 relative; axis j) is row 6 b + j of the state, its velocity row 6 b + j + 3. (Loops run over b and j:
// a 16-lane copy loop indexed by p < 3 ? p : p + 3 gave wrong rows in this file under GCC 12 -O3; seen in a debug
// run, not reduced to a compiler report.)
constexpr std::size_t npos = 6;

// The position-type rows of the states y.
inline void positions_of(const double (&y)[nvar][W], double (&x)[npos][W]) noexcept
{
    for (std::size_t j = 0; j < 3; ++j)
        for (std::size_t l = 0; l < W; ++l) {
            x[j][l] = y[j][l];
            x[3 + j][l] = y[6 + j][l];
        }
}

// One chunk of W slots. Variable r of slot l at [r][l]; F[0] = accelerations at (t, y), F[1..11] those of the stages,
// F[12] those at (t + h, y_new).
struct alignas(64) chunk {
    double y[nvar][W];
    double F[13][npos][W];
    double ys[npos][W]; // stage positions
    double yn[nvar][W]; // candidate state at t + h
    double t[W];        // [s] slot time
    double h[W];        // [s] step being attempted
    double ts[W];       // [s] stage time
    double err[W];      // [-] error norm of the attempt
    double q[W];        // [-] err^(-1/8), the controller's step factor before safety and limits
    double g[W];        // [-] impact function at y_new
    double fin[W];      // [-] sum of y_new and F[12]: finite iff both are
    double rtol[W];     // [-] slot's relative-state tolerance (lane_tolerances_for)
    double rtol_c[W];   // [-] slot's chief tolerance
    // The last accepted step's start (dense output): time, state and accelerations.
    double t_prev[W];
    double y_prev[nvar][W];
    double F_prev[npos][W];
    double t_new[W]; // [s] time the slot moves to if its attempt is accepted
};

// acc = sum_j coef[j] F[j] over the non-zero coefficients j < J, expanded at compile time.
template <const double* coef, std::size_t... J>
inline void combine(const chunk& ch, [[maybe_unused]] std::size_t p, double (&acc)[W],
                    std::index_sequence<J...>) noexcept
{
    for (std::size_t l = 0; l < W; ++l) acc[l] = 0.0;
    (
        [&] {
            if constexpr (coef[J] != 0.0)
                for (std::size_t l = 0; l < W; ++l) acc[l] += coef[J] * ch.F[J][p][l];
        }(),
        ...);
}

// The six weight vectors of a step's result and error estimates, one row each: velocity and position of the new point
// (b, b A), the 5th-order error (e5, e5 A) and the 3rd-order error (e3, e3 A), velocity then position.
enum : std::size_t { w_bv, w_bx, w_e5v, w_e5x, w_e3v, w_e3x, n_step_weights };
struct step_weight_table {
    double w[n_step_weights][12] = {};
};
constexpr step_weight_table make_step_weights() noexcept
{
    const double* const rows[n_step_weights] = {dop_b, rkn.bA, dop_e5, rkn.e5A, rkn.e3, rkn.e3A};
    step_weight_table t;
    for (std::size_t i = 0; i < n_step_weights; ++i)
        for (std::size_t j = 0; j < 12; ++j) t.w[i][j] = rows[i][j];
    return t;
}
inline constexpr step_weight_table step_weights = make_step_weights();

// The W lanes of one chunk row as a GCC vector (two AVX-512 registers): the six sums below stay in registers.
using lanes_v = double __attribute__((vector_size(sizeof(double) * W)));
using lanes_u = std::uint64_t __attribute__((vector_size(sizeof(double) * W))); // bit masks over the lanes
inline constexpr std::uint64_t all_lanes_set = ~std::uint64_t{0};
[[nodiscard]] inline lanes_v load_lanes(const double (&x)[W]) noexcept
{
    lanes_v v;
    std::memcpy(&v, x, sizeof v);
    return v;
}
inline void store_lanes(double (&x)[W], const lanes_v& v) noexcept
{
    std::memcpy(x, &v, sizeof v);
}

// acc[I] = sum_j step_weights[I][j] F[j] of variable p for all six rows in ONE pass over the stages (each stage's
// accelerations loaded once, not six times); every sum adds its non-zero terms in increasing j from 0, the same
// operations as one combine() per row.
template <std::size_t i, std::size_t j> inline void add_step_term(lanes_v& acc, const lanes_v& f) noexcept
{
    if constexpr (step_weights.w[i][j] != 0.0) acc += step_weights.w[i][j] * f;
}
template <std::size_t j, std::size_t... I>
inline void add_step_stage(const chunk& ch, std::size_t p, lanes_v (&acc)[n_step_weights],
                           std::index_sequence<I...>) noexcept
{
    const lanes_v f = load_lanes(ch.F[j][p]);
    (add_step_term<I, j>(acc[I], f), ...);
}
template <std::size_t... J>
inline void combine_step_weights(const chunk& ch, std::size_t p, lanes_v (&acc)[n_step_weights],
                                 std::index_sequence<J...>) noexcept
{
    for (lanes_v& a : acc) a = lanes_v{};
    (add_step_stage<J>(ch, p, acc, std::make_index_sequence<n_step_weights>{}), ...);
}

// Stage S's positions r + h (c_S v + h sum_k (A^2)_Sk F_k) and time.
template <std::size_t S> inline void stage_positions(chunk& ch) noexcept
{
    for (std::size_t b = 0; b < 2; ++b)
        for (std::size_t j = 0; j < 3; ++j) {
            const std::size_t p = 3 * b + j, r = 6 * b + j;
            double acc[W];
            combine<rkn.a2[S]>(ch, p, acc, std::make_index_sequence<S - 1>{}); // (A^2)_Sk = 0 for k >= S - 1
            for (std::size_t l = 0; l < W; ++l)
                ch.ys[p][l] = ch.y[r][l] + ch.h[l] * (dop_c[S] * ch.y[r + 3][l] + ch.h[l] * acc[l]);
        }
    for (std::size_t l = 0; l < W; ++l) ch.ts[l] = ch.t[l] + dop_c[S] * ch.h[l];
}

// The accelerations F at the positions x (chief 0..2, relative 3..5) and the times tt of the W slots.
inline void accelerations(const constants& c, const force_model& fm, const double (&tt)[W], const double (&x)[npos][W],
                          double (&F)[npos][W]) noexcept
{
    static_assert(W == force_block_lanes && npos == 6);
    accelerations_block(c, fm, tt, x, F);
}

template <std::size_t... S>
inline void all_stages(const constants& c, const force_model& fm, chunk& ch, std::index_sequence<S...>) noexcept
{
    ((stage_positions<S + 1>(ch), accelerations(c, fm, ch.ts, ch.ys, ch.F[S + 1])), ...);
}

// One DOP853 attempt of every slot from (t, y, F[0]) with its step h: y_new, the error norm, F(t + h, y_new), the
// impact function and the finiteness check.
void attempt(const constants& c, const force_model& fm, const truth_tolerances& tol, chunk& ch) noexcept
{
    all_stages(c, fm, ch, std::make_index_sequence<11>{});
    // Error scales per slot from the state at the step start.
    double sc[4][W];
    for (std::size_t l = 0; l < W; ++l) {
        double n2[4];
        for (std::size_t v = 0; v < 4; ++v) {
            const double a = ch.y[3 * v][l], b = ch.y[3 * v + 1][l], d = ch.y[3 * v + 2][l];
            n2[v] = std::sqrt(a * a + b * b + d * d);
        }
        sc[0][l] = 1.0 / (ch.rtol_c[l] * n2[0] + tol.atol_pos);
        sc[1][l] = 1.0 / (ch.rtol_c[l] * n2[1] + tol.atol_vel);
        sc[2][l] = 1.0 / (ch.rtol[l] * n2[2] + tol.atol_pos);
        sc[3][l] = 1.0 / (ch.rtol[l] * (n2[3] + n2[1] / n2[0] * n2[2]) + tol.atol_vel);
    }
    lanes_v s5{}, s3{};
    for (std::size_t b = 0; b < 2; ++b)
        for (std::size_t j = 0; j < 3; ++j) {
            const std::size_t p = 3 * b + j, r = 6 * b + j;
            lanes_v acc[n_step_weights];
            combine_step_weights(ch, p, acc, std::make_index_sequence<12>{});
            const lanes_v h = load_lanes(ch.h), x = load_lanes(ch.y[r]), v = load_lanes(ch.y[r + 3]);
            store_lanes(ch.yn[r], x + h * (v + h * acc[w_bx]));
            store_lanes(ch.yn[r + 3], v + h * acc[w_bv]);
            // Hairer's sums e . k without the factor h: for a position, e . V = h (e A) . F; for a velocity e . F.
            const lanes_v wx = load_lanes(sc[2 * b]), wv = load_lanes(sc[2 * b + 1]);
            const lanes_v d5x = h * acc[w_e5x] * wx, d3x = h * acc[w_e3x] * wx;
            const lanes_v d5v = acc[w_e5v] * wv, d3v = acc[w_e3v] * wv;
            s5 += d5x * d5x + d5v * d5v;
            s3 += d3x * d3x + d3v * d3v;
        }
    double s5_l[W], s3_l[W];
    store_lanes(s5_l, s5);
    store_lanes(s3_l, s3);
    for (std::size_t l = 0; l < W; ++l) {
        const double den = s5_l[l] + 0.01 * s3_l[l];
        ch.err[l] = den > 0.0 ? std::abs(ch.h[l]) * s5_l[l] / std::sqrt(den * double(nvar)) : 0.0;
        ch.ts[l] = ch.t[l] + ch.h[l];
    }
    // err^(-1/8) as three square roots, for all slots in one vector pass (the controller reads it per slot).
    for (std::size_t l = 0; l < W; ++l) {
        const double e = ch.err[l];
        ch.q[l] = e > 0.0 ? 1.0 / std::sqrt(std::sqrt(std::sqrt(e))) : 1e3;
    }
    double xn[npos][W];
    positions_of(ch.yn, xn);
    accelerations(c, fm, ch.ts, xn, ch.F[12]);
    const double ire2 = 1.0 / (c.r_e * c.r_e);
    for (std::size_t l = 0; l < W; ++l) {
        double rc2 = 0.0, rd2 = 0.0, s = 0.0;
        for (std::size_t j = 0; j < 3; ++j) {
            const double a = ch.yn[j][l], b = a + ch.yn[6 + j][l];
            rc2 += a * a;
            rd2 += b * b;
        }
        for (std::size_t r = 0; r < nvar; ++r) s += ch.yn[r][l];
        for (std::size_t p = 0; p < npos; ++p) s += ch.F[12][p][l];
        ch.g[l] = std::min(rc2, rd2) * ire2 - 1.0;
        ch.fin[l] = s + ch.err[l];
    }
}

// Dense output: the degree-8 Hermite interpolant of each position-type variable through the last three points of its
// lane (the accepted step's start t0, the current step's start t1 and end t2 = t1 + h), matching value, first and
// second derivative (position, velocity, acceleration) at each. Its error is
// f^(9) (t - t0)^3 (t - t1)^3 (t - t2)^3 / 9!, O(h^9) like the method's local error, and it needs no extra force
// evaluations; the velocity is its derivative (O(h^8)). Newton form on the nodes z = (x0, x0, x0, 0, 0, 0, h, h, h)
// in local time x = t - t1 (x0 = t0 - t1 < 0): p(x) = sum_j newton_j prod_{i < j} (x - z_i), the coefficients the
// confluent divided differences, for every slot at once (one vector operation per table entry and variable).
// Node group of table row i: i / 3; the three distinct node differences per slot are h - 0, 0 - x0 and h - x0.
struct dense_output {
    double newton[9][npos][W]; // Newton coefficients per variable and slot
    double x0[W];              // [s] t0 - t1
};

void make_dense_output(const chunk& ch, dense_output& d) noexcept
{
    double inv[3][W]; // [1/s] 1 / (z_b - z_a) for node groups (a, b) = (0, 1), (1, 2), (0, 2)
    for (std::size_t l = 0; l < W; ++l) {
        d.x0[l] = ch.t_prev[l] - ch.t[l];
        inv[0][l] = 1.0 / -d.x0[l];
        inv[1][l] = 1.0 / ch.h[l];
        inv[2][l] = 1.0 / (ch.h[l] - d.x0[l]);
    }
    // Values, first and second derivatives at the three nodes (variable v = 3 b + j is state row 6 b + j).
    const double(*const y[3])[W] = {ch.y_prev, ch.y, ch.yn};
    const double(*const acc[3])[W] = {ch.F_prev, ch.F[0], ch.F[12]};
    for (std::size_t b = 0; b < 2; ++b)
        for (std::size_t j = 0; j < 3; ++j) {
            const std::size_t v = 3 * b + j, r = 6 * b + j;
            double dd[9][W];
            for (std::size_t i = 0; i < 9; ++i)
                for (std::size_t l = 0; l < W; ++l) dd[i][l] = y[i / 3][r][l];
            for (std::size_t l = 0; l < W; ++l) d.newton[0][v][l] = dd[0][l];
#pragma GCC unroll 8
            for (std::size_t k = 1; k < 9; ++k) {
#pragma GCC unroll 8
                for (std::size_t i = 0; i + k < 9; ++i) {
                    const std::size_t ga = i / 3, gb = (i + k) / 3;
                    if (ga == gb) { // one node: the k-th derivative / k! (k <= 2)
                        for (std::size_t l = 0; l < W; ++l) dd[i][l] = k == 1 ? y[ga][r + 3][l] : 0.5 * acc[ga][v][l];
                    } else {
                        const double(&w)[W] = inv[ga == 0 && gb == 1 ? 0 : ga == 1 ? 1 : 2];
                        for (std::size_t l = 0; l < W; ++l) dd[i][l] = (dd[i + 1][l] - dd[i][l]) * w[l];
                    }
                }
                for (std::size_t l = 0; l < W; ++l) d.newton[k][v][l] = dd[0][l];
            }
        }
}

// Position and velocity of variable v of slot l at local time x from the Newton form (Horner, with its derivative).
[[nodiscard]] std::pair<double, double> dense_eval(const dense_output& d, const chunk& ch, std::size_t v, std::size_t l,
                                                   double x) noexcept
{
    const double z[3] = {d.x0[l], 0.0, ch.h[l]};
    double p = d.newton[8][v][l], dp = 0.0;
    for (std::size_t j = 8; j-- > 0;) {
        const double u = x - z[j / 3];
        dp = dp * u + p;
        p = p * u + d.newton[j][v][l];
    }
    return {p, dp};
}

enum class slot_mode : std::uint8_t { idle, init, step, root };

struct slot {
    slot_mode mode = slot_mode::idle;
    std::size_t lane = 0;  // index into out's lanes
    std::size_t k = 0;     // next output index
    double h_next = 0.0;   // [s] step the controller proposes
    bool rejected = false; // last attempt was rejected
    bool clipped = false;  // the current attempt was shortened to reach t[k]
    bool has_prev = false; // an accepted step lies behind (dense output possible)
    std::span<const double> t; // [s] the lane's output times
    long steps_since_output = 0;
    // Root search on the step length from the step start: g(lo) > 0 >= g(hi).
    double lo = 0.0, g_lo = 0.0, hi = 0.0, g_hi = 0.0;
    int side = 0; // Illinois: which end was kept last (-1 lo, +1 hi)
    int root_iter = 0;
};

state6 lane_state(const double (&x)[nvar][W], std::size_t l, std::size_t offset) noexcept
{
    state6 s;
    for (std::size_t j = 0; j < 6; ++j) s[static_cast<Eigen::Index>(j)] = x[offset + j][l];
    return s;
}

class chunk_runner {
  public:
    chunk_runner(const constants& c, const force_model& fm, const truth_options& opt,
                 std::span<const std::size_t> lanes, const std::vector<double>& y0, output_grid grid,
                 truth_batch_result& out, std::vector<std::size_t>& failed)
        : c_(c), fm_(fm), opt_(opt), lanes_(lanes), y0_(y0), grid_(grid), out_(out), failed_(failed), writer_(c, fm, out)
    {
    }

    void run()
    {
        ch_ = {};
        for (std::size_t l = 0; l < W; ++l) fill(l);
        // Slots left empty from the start carry slot 0's state (finite values, nothing raised).
        for (std::size_t l = 1; l < W; ++l)
            if (slots_[l].mode == slot_mode::idle)
                for (std::size_t r = 0; r < nvar; ++r) ch_.y[r][l] = ch_.y[r][0];
        for (std::size_t l = 0; l < W; ++l)
            if (slots_[l].mode == slot_mode::idle) {
                ch_.rtol[l] = ch_.rtol[0];
                ch_.rtol_c[l] = ch_.rtol_c[0];
            }
        while (std::any_of(slots_, slots_ + W, [](const slot& s) { return s.mode != slot_mode::idle; })) {
            if (std::any_of(slots_, slots_ + W, [](const slot& s) { return s.mode == slot_mode::init; })) {
                // F at the start of the new lanes only: the others keep theirs (a lane's bits never depend on when
                // its chunk-mates start).
                double x[npos][W], F0[npos][W];
                positions_of(ch_.y, x);
                accelerations(c_, fm_, ch_.t, x, F0);
                for (std::size_t p = 0; p < npos; ++p)
                    for (std::size_t l = 0; l < W; ++l)
                        if (slots_[l].mode == slot_mode::init) ch_.F[0][p][l] = F0[p][l];
                out_.stats.rhs_evals +=
                    std::count_if(slots_, slots_ + W, [](const slot& s) { return s.mode == slot_mode::init; });
                for (std::size_t l = 0; l < W; ++l)
                    if (slots_[l].mode == slot_mode::init) slots_[l].mode = slot_mode::step;
            }
            for (std::size_t l = 0; l < W; ++l) choose_step(l);
            attempt(c_, fm_, opt_.tol, ch_);
            out_.stats.rhs_evals +=
                12 * std::count_if(slots_, slots_ + W, [](const slot& s) { return s.mode != slot_mode::idle; });
            bool any_accept = false;
            dense_ready_ = false;
            for (std::size_t l = 0; l < W; ++l) {
                accept_[l] = 0;
                if (slots_[l].mode == slot_mode::step) {
                    any_accept |= after_step(l);
                } else if (slots_[l].mode == slot_mode::root) {
                    any_accept |= after_root_trial(l);
                }
            }
            if (any_accept) commit();
            for (std::size_t l = 0; l < W; ++l)
                if (finished_[l]) {
                    finished_[l] = false;
                    fill(l);
                }
        }
        writer_.flush();
    }

  private:
    const constants& c_;
    const force_model& fm_;
    const truth_options& opt_;
    std::span<const std::size_t> lanes_;
    const std::vector<double>& y0_;
    output_grid grid_;
    truth_batch_result& out_;
    std::vector<std::size_t>& failed_;
    truth_output_writer writer_; // flushed at the end of run(), before any failed lane is re-run
    std::size_t next_ = 0;       // next lane of lanes_ to load
    chunk ch_{};
    slot slots_[W];
    std::uint64_t accept_[W] = {}; // all bits set in a slot whose attempt was accepted, else 0
    bool finished_[W] = {};
    dense_output dense_{};     // the Newton tables of the current attempt (made for all slots when one needs them)
    bool dense_ready_ = false; // dense_ is that of the current attempt

    static constexpr double eps = std::numeric_limits<double>::epsilon();

    [[nodiscard]] bool at_time(double tk, double tc) const noexcept
    {
        return tk - tc <= 4.0 * eps * std::max(std::abs(tk), std::abs(tc));
    }

    // Load the next lane of the call into slot l, or leave it idle (its last state stays: finite, harmless).
    void fill(std::size_t l)
    {
        slot& s = slots_[l];
        s = slot{};
        while (next_ < lanes_.size()) {
            s = slot{};
            const std::size_t g = lanes_[next_++];
            const std::size_t N = out_.n;
            for (std::size_t r = 0; r < nvar; ++r) ch_.y[r][l] = y0_[r * N + g];
            ch_.t[l] = 0.0;
            s.lane = g;
            s.t = grid_.of(g);
            out_.stats.systems += 1;
            // A lane that starts below the surface is an impact at t = 0 (outputs at t = 0 kept).
            const state6 rvC = lane_state(ch_.y, l, 0), rel = lane_state(ch_.y, l, 6);
            if (opt_.detect_impact &&
                std::min(rvC.head<3>().squaredNorm(), (rvC + rel).head<3>().squaredNorm()) < c_.r_e * c_.r_e) {
                out_.status[g] = truth_status::impact;
                out_.t_stop[g] = 0.0;
                std::size_t k = 0;
                for (; k < s.t.size() && at_time(s.t[k], 0.0); ++k) writer_.add(s.t[k], rvC, rel, k, g);
                out_.set_nan_from(g, k);
                continue;
            }
            s.mode = slot_mode::init;
            const lane_tolerances lt = lane_tolerances_for(opt_.tol, rvC, s.t.back(), c_.mu);
            ch_.rtol[l] = lt.rtol;
            ch_.rtol_c[l] = lt.rtol_chief;
            // First step: 1/50 rad of the chief's angular motion at its current radius and speed (the controller
            // corrects it within a few steps).
            s.h_next = 0.02 * rvC.head<3>().norm() / rvC.tail<3>().norm();
            write_start_outputs(l);
            if (s.k == s.t.size()) {
                // Every output at t = 0: done at once, the slot takes the next lane.
                out_.t_stop[g] = s.t.back();
                continue;
            }
            return;
        }
        // Nothing left: idle slot with a finite state and zero step.
        s.mode = slot_mode::idle;
    }

    [[nodiscard]] bool near(double a, double b) const noexcept
    {
        return std::abs(a - b) <= 4.0 * eps * std::max(std::abs(a), std::abs(b));
    }

    // Outputs at the slot's start time, from its state.
    void write_start_outputs(std::size_t l)
    {
        slot& s = slots_[l];
        while (s.k < s.t.size() && at_time(s.t[s.k], ch_.t[l])) {
            writer_.add(s.t[s.k], lane_state(ch_.y, l, 0), lane_state(ch_.y, l, 6), s.k, s.lane);
            ++s.k;
        }
    }

    // Outputs up to t2, the end of the slot's accepted step (state y_new): at t2 the state itself, inside the step the
    // Hermite interpolant through the previous step's start, this step's start and t2. Without a previous step the
    // step was clipped at the next output, so every output it reaches is at t2.
    void write_outputs_through(std::size_t l, double t2)
    {
        slot& s = slots_[l];
        const double t1 = ch_.t[l];
        for (; s.k < s.t.size() && at_time(s.t[s.k], t2); ++s.k) {
            const double tk = s.t[s.k];
            state6 chief = lane_state(ch_.yn, l, 0), rel = lane_state(ch_.yn, l, 6);
            if (s.has_prev && !near(tk, t2)) {
                if (!dense_ready_) {
                    make_dense_output(ch_, dense_);
                    dense_ready_ = true;
                }
                for (Eigen::Index j = 0; j < 3; ++j) {
                    const auto [xc, vc] = dense_eval(dense_, ch_, static_cast<std::size_t>(j), l, tk - t1);
                    const auto [xr, vr] = dense_eval(dense_, ch_, static_cast<std::size_t>(j) + 3, l, tk - t1);
                    chief[j] = xc;
                    chief[j + 3] = vc;
                    rel[j] = xr;
                    rel[j + 3] = vr;
                }
            }
            writer_.add(tk, chief, rel, s.k, s.lane);
            s.steps_since_output = 0;
        }
    }

    void finish_ok(std::size_t l)
    {
        slot& s = slots_[l];
        out_.t_stop[s.lane] = s.t.back();
        s.mode = slot_mode::idle;
        finished_[l] = true;
    }

    void fail(std::size_t l)
    {
        slot& s = slots_[l];
        failed_.push_back(s.lane);
        s.mode = slot_mode::idle;
        finished_[l] = true;
    }

    void choose_step(std::size_t l) noexcept
    {
        slot& s = slots_[l];
        if (s.mode == slot_mode::step) {
            // The first step ends at the next output (no interpolant yet), later ones only at the last.
            const double to_out = (s.has_prev ? s.t.back() : s.t[s.k]) - ch_.t[l];
            s.clipped = s.h_next >= to_out;
            ch_.h[l] = s.clipped ? to_out : s.h_next;
        } else if (s.mode == slot_mode::root) {
            // Regula falsi on the step length, Illinois-weighted; the bracket's upper end once it is tight enough.
            const double width = s.hi - s.lo;
            double h = s.lo + width * s.g_lo / (s.g_lo - s.g_hi);
            if (!(h > s.lo && h < s.hi)) h = 0.5 * (s.lo + s.hi);
            if (width <= 8.0 * eps * (std::abs(ch_.t[l]) + s.hi) || s.root_iter >= 60) h = s.hi;
            ch_.h[l] = h;
        } else {
            ch_.h[l] = 0.0;
        }
    }

    // Controller after a normal attempt. Returns true if the step is accepted (commit() then moves y_new in).
    bool after_step(std::size_t l)
    {
        slot& s = slots_[l];
        const double err = ch_.err[l], h = ch_.h[l];
        if (!std::isfinite(ch_.fin[l])) {
            // A non-finite attempt: shrink like a rejection, give up below rounding.
            out_.stats.err_fails += 1;
            s.h_next = h / 6.0;
            s.rejected = true;
            if (s.h_next <= 4.0 * eps * std::abs(ch_.t[l])) fail(l);
            return false;
        }
        const double q = ch_.q[l];
        if (err <= 1.0) {
            if (opt_.detect_impact && ch_.g[l] < 0.0) {
                s.mode = slot_mode::root;
                s.lo = 0.0;
                s.g_lo = impact_function_start(l);
                s.hi = h;
                s.g_hi = ch_.g[l];
                s.side = 0;
                s.root_iter = 0;
                return false;
            }
            double fac = std::clamp(0.9 * q, 1.0 / 3.0, 6.0);
            if (s.rejected) fac = std::min(fac, 1.0);
            // After a clipped step, resume the step the controller wanted before the clip.
            s.h_next = s.clipped ? std::max(h * fac, s.h_next) : h * fac;
            s.rejected = false;
            accept_[l] = all_lanes_set;
            ch_.t_new[l] = s.clipped ? (s.has_prev ? s.t.back() : s.t[s.k]) : ch_.t[l] + h;
            out_.stats.steps += 1;
            out_.stats.lane_steps += 1;
            ++s.steps_since_output;
            write_outputs_through(l, ch_.t_new[l]);
            s.has_prev = true;
            if (s.k == s.t.size()) {
                finish_ok(l);
            } else if (s.steps_since_output > opt_.max_steps) {
                fail(l);
            }
            return true;
        }
        out_.stats.err_fails += 1;
        s.h_next = h * std::max(0.9 * q, 1.0 / 3.0);
        s.rejected = true;
        if (s.h_next <= 4.0 * eps * std::abs(ch_.t[l])) fail(l);
        return false;
    }

    [[nodiscard]] double impact_function_start(std::size_t l) const noexcept
    {
        double rc2 = 0.0, rd2 = 0.0;
        for (std::size_t j = 0; j < 3; ++j) {
            const double a = ch_.y[j][l], b = a + ch_.y[6 + j][l];
            rc2 += a * a;
            rd2 += b * b;
        }
        return std::min(rc2, rd2) / (c_.r_e * c_.r_e) - 1.0;
    }

    // Root search after one trial step of length h from the step start.
    bool after_root_trial(std::size_t l)
    {
        slot& s = slots_[l];
        const double h = ch_.h[l], g = ch_.g[l];
        ++s.root_iter;
        if (!std::isfinite(ch_.fin[l])) {
            fail(l);
            return false;
        }
        if (h == s.hi) {
            // The bracket's upper end: the lane stops here (|r| = R_E to the bracket width).
            accept_[l] = all_lanes_set;
            ch_.t_new[l] = ch_.t[l] + h;
            out_.stats.steps += 1;
            out_.stats.lane_steps += 1;
            const std::size_t g_lane = s.lane;
            out_.status[g_lane] = truth_status::impact;
            out_.t_stop[g_lane] = ch_.t_new[l];
            write_outputs_through(l, ch_.t_new[l]);
            out_.set_nan_from(g_lane, s.k);
            s.mode = slot_mode::idle;
            finished_[l] = true;
            return true;
        }
        if (g <= 0.0) {
            s.hi = h;
            s.g_hi = g;
            if (s.side == 1) s.g_lo *= 0.5;
            s.side = 1;
        } else {
            s.lo = h;
            s.g_lo = g;
            if (s.side == -1) s.g_hi *= 0.5;
            s.side = -1;
        }
        return false;
    }

    // In the slots whose attempt was accepted: the step's start becomes the previous point (dense output), y_new and
    // F(t + h, y_new) the current one.
    void commit() noexcept
    {
        // Bitwise selects on the lane mask, whole vectors at a time (a loop of data-dependent branches otherwise).
        lanes_u accepted;
        std::memcpy(&accepted, accept_, sizeof accepted);
        const auto move = [&](double(&dst)[W], const double(&src)[W]) {
            lanes_u d, s;
            std::memcpy(&d, dst, sizeof d);
            std::memcpy(&s, src, sizeof s);
            d = (s & accepted) | (d & ~accepted);
            std::memcpy(dst, &d, sizeof d);
        };
        move(ch_.t_prev, ch_.t);
        move(ch_.t, ch_.t_new);
        for (std::size_t r = 0; r < nvar; ++r) {
            move(ch_.y_prev[r], ch_.y[r]);
            move(ch_.y[r], ch_.yn[r]);
        }
        for (std::size_t p = 0; p < npos; ++p) {
            move(ch_.F_prev[p], ch_.F[0][p]);
            move(ch_.F[0][p], ch_.F[12][p]);
        }
    }
};

} // namespace

void dop853_integrate(const constants& c, const force_model& fm, const truth_options& opt,
                      std::span<const std::size_t> lanes, const std::vector<double>& y0, output_grid grid,
                      truth_batch_result& out, std::vector<std::size_t>& failed)
{
    auto runner = std::make_unique<chunk_runner>(c, fm, opt, lanes, y0, grid, out, failed);
    runner->run();
}

} // namespace relmc
