// DOP853 (Dormand-Prince 8(5,3); Hairer, Norsett & Wanner, Solving Ordinary Differential Equations I, 2nd ed.,
// sec. II.10; coefficients of their dop853.f) in Runge-Kutta-Nystrom form (nystrom_method.hpp): the truth's first
// batch method, kept beside the RKN 8(6) as `integrator = "dop853"` (docs/studies.md, [truth]).
//
// The forces depend on positions only, so for the position-type variables the stage values need no stage
// velocities: with V_j = v + h sum_k a_jk F_k,
//     x_S = x + h sum_j a_Sj V_j = x + h (c_S v + h sum_k (A^2)_Sk F_k)          (sum_j a_Sj = c_S),
//     x_new = x + h (v + h sum_k (b A)_k F_k),   v_new = v + h sum_k b_k F_k,
// and the position parts of the error estimates, sum_j e_j V_j = h sum_k (e A)_k F_k since sum_j e_j = 0 for both
// error weight vectors. This is DOP853 itself (the same numbers up to rounding), with stage sums over the 6
// accelerations instead of the 12 derivatives. The products are formed at compile time in long double. A step takes
// the stages 2 .. 12 of the published numbering (m = 11; the twelfth has c = 1 but is not the new point) and
// F(t + h, x_new), the next step's first stage: 12 force evaluations a step.
#pragma once

#include "truth/nystrom_method.hpp"

namespace relmc {

namespace dop853_tableau {

// The tableau as published: nodes c, stage matrix a, 8th-order weights b, the 3rd-order weights bhh of the second
// error estimate (e3 = b - bhh) and the 5th-order error weights e5.
// Checked when written: every row of a sums to its c, sum b = sum bhh = 1, sum e5 = 0, b . c^k = 1 / (k + 1) for
// k <= 7, all to < 1e-27 in exact rational arithmetic on the decimal strings.
inline constexpr double c[12] = {0.0,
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
inline constexpr double a[12][12] = {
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
inline constexpr double b[12] = {5.42937341165687622380535766363e-2,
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
inline constexpr double bhh[12] = {
    0.244094488188976377952755905512,   0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.733846688281611857341361741547, 0.0, 0.0,
    0.220588235294117647058823529412e-1};
inline constexpr double e5[12] = {0.1312004499419488073250102996e-1,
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

} // namespace dop853_tableau

inline constexpr nystrom_method dop853_method = [] {
    using namespace dop853_tableau;
    nystrom_method M;
    M.m = 11;
    M.order = 8;
    M.two_estimates = true;
    for (std::size_t k = 0; k < 12; ++k) {
        long double e5A = 0.0L, e3A = 0.0L;
        for (std::size_t j = 0; j < 12; ++j) {
            e5A += static_cast<long double>(e5[j]) * a[j][k];
            e3A += (static_cast<long double>(b[j]) - bhh[j]) * a[j][k];
        }
        M.c[k] = c[k];
        // DOP853 satisfies sum_j b_j a_jk = b_k (1 - c_k) (checked below): the exact form keeps b's zeros.
        M.bx[k] = static_cast<double>(static_cast<long double>(b[k]) * (1.0L - c[k]));
        M.bv[k] = b[k];
        M.ex[k] = static_cast<double>(e5A);
        M.ev[k] = e5[k];
        M.ex3[k] = static_cast<double>(e3A);
        M.ev3[k] = static_cast<double>(static_cast<long double>(b[k]) - bhh[k]);
        for (std::size_t s = 0; s < 12; ++s) {
            long double a2 = 0.0L;
            for (std::size_t j = 0; j < 12; ++j)
                a2 += static_cast<long double>(a[s][j]) * static_cast<long double>(a[j][k]);
            M.a[s][k] = static_cast<double>(a2);
            M.av[s][k] = a[s][k]; // DOP853's own stage velocities (nystrom_method.hpp)
        }
    }
    return M;
}();

// Checks of the derived weights against conditions DOP853 satisfies: the quadrature conditions of order 8
// (nystrom_method.hpp), b A = b (1 - c) column by column, and sum_k (A^2)_Sk = (A c)_S = c_S^2 / 2 for every stage
// but the second (DOP853's simplifying assumption; the second stage has A c = 0). Tolerance 1e-13: the tableau's
// entries (up to 44 in size) rounded to double; a wrong index or coefficient breaks a condition by far more.
constexpr bool dop853_conditions_hold() noexcept
{
    using namespace dop853_tableau;
    using nystrom_checks::near;
    const nystrom_method& M = dop853_method;
    bool ok = nystrom_checks::quadrature_conditions_hold(M, 1e-13L);
    for (std::size_t k = 0; k < 12; ++k) {
        long double bA = 0.0L;
        for (std::size_t j = 0; j < 12; ++j) bA += static_cast<long double>(b[j]) * a[j][k];
        ok = ok && near(bA, M.bx[k], 1e-13L);
    }
    for (std::size_t s = 1; s <= M.m; ++s) {
        long double sum = 0.0L;
        for (std::size_t k = 0; k < 12; ++k) sum += M.a[s][k];
        ok = ok && near(sum, s == 1 ? 0.0L : 0.5L * c[s] * c[s], 1e-13L);
    }
    return ok;
}
static_assert(dop853_conditions_hold(), "DOP853 in Nystrom form: the derived weights break an order condition");

} // namespace relmc
