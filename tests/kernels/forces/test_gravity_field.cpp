// Tests of relmc/kernels/forces/gravity_field.hpp and sha256.hpp: the coefficient-file parser and its error messages,
// SHA-256 against the FIPS 180-4 example vectors and sha256sum, the field's J2 against forces.hpp's J2 formulas, the
// accelerations and the pair-recursion differential against an independent quad-precision reference, the lane paths
// against the scalar call, degree 180 at the Earth's surface.
//
// Reference (ref_accel): the gradient of the potential in spherical coordinates (radial, latitude, longitude
// derivatives of the fully normalized series) with UNNORMALIZED associated Legendre functions P_nm(sin phi) from the
// textbook recursion ((n-m) P_nm = (2n-1) t P_{n-1,m} - (n+m-1) P_{n-2,m}, P_mm = (2m-1)!! cos^m phi), their latitude
// derivative from (t^2 - 1) dP_nm/dt = n t P_nm - (n+m) P_{n-1,m}, and N_nm = sqrt((2 - delta_m0)(2n+1)(n-m)!/(n+m)!)
// from factorials: none of the kernel's normalized recursion constants, Cartesian V/W functions or acceleration
// factors is shared. In
// __float128 (113 bits; 360! ~ 1e768 is inside its range): the direct difference at 1 m loses log2(r/rho) ~ 23 bits,
// leaving ~1e-26 relative, far below the tolerances, so it is exact for the purpose (as in
// tests/kernels/forces/test_forces.cpp).
#include "relmc/kernels/core/constants.hpp"
#include "relmc/kernels/core/sha256.hpp"
#include "relmc/kernels/forces/forces.hpp"
#include "relmc/kernels/forces/gravity_field.hpp"

#include "support/quad_vectors.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace relmc;

namespace {

using namespace quad_vectors;

// Field acceleration of degrees 2..N, orders 0..min(n, M), at r (Earth-fixed), in quad. Not at the poles (x = y = 0).
q3 ref_accel(const gravity_field& f, int N, int M, const q3& r)
{
    const quad rxy = qsqrt(r[0] * r[0] + r[1] * r[1]);
    const quad rn = qsqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    const quad t = r[2] / rn, u = rxy / rn; // sin, cos of the latitude
    const quad cl = r[0] / rxy, sl = r[1] / rxy;
    std::vector<quad> fact(2 * N + 2);
    fact[0] = 1;
    for (std::size_t k = 1; k < fact.size(); ++k) fact[k] = fact[k - 1] * quad(k);
    quad gr = 0, gphi = 0, glam = 0; // r^2/GM times dU/dr, (1/r) dU/dphi, 1/(r cos phi) dU/dlambda
    quad cm = 1, sm = 0;             // cos m lambda, sin m lambda
    quad pmm = 1;                    // P_mm
    for (int m = 0; m <= M; ++m) {
        if (m > 0) {
            const quad c2 = cm * cl - sm * sl, s2 = sm * cl + cm * sl;
            cm = c2, sm = s2;
            pmm *= quad(2 * m - 1) * u;
        }
        // P_{n,m} for n = m..N; the derivative needs P_{n-1,m}.
        quad p2 = 0, p1 = pmm; // P_{n-2,m}, P_{n-1,m} at the loop's start n = m: p1 = P_mm, p2 = P_{m-1,m} = 0
        quad pprev = 0;        // P_{n-1,m}
        quad p = pmm;
        for (int n = m; n <= N; ++n) {
            if (n == m) {
                p = pmm;
                pprev = 0;
            } else {
                p = (quad(2 * n - 1) * t * p1 - quad(n + m - 1) * p2) / quad(n - m);
                pprev = p1;
                p2 = p1;
                p1 = p;
            }
            if (n < 2) continue;
            const quad Nnm = qsqrt(quad(m == 0 ? 1 : 2) * quad(2 * n + 1) * fact[n - m] / fact[n + m]);
            const quad dp = -(quad(n) * t * p - quad(n + m) * pprev) / u; // dP_nm / dphi
            quad Rr = 1;
            for (int k = 0; k < n; ++k) Rr *= quad(f.r_ref) / rn;
            const quad C = f.c_nm(n, m), S = f.s_nm(n, m);
            const quad cs = C * cm + S * sm, sc = S * cm - C * sm;
            gr += -quad(n + 1) * Rr * Nnm * p * cs;
            gphi += Rr * Nnm * dp * cs;
            glam += Rr * Nnm * (p / u) * quad(m) * sc;
        }
    }
    const quad k = quad(f.mu) / (rn * rn);
    gr *= k, gphi *= k, glam *= k;
    // e_r, e_phi, e_lambda in F.
    return {gr * u * cl - gphi * t * cl - glam * sl, gr * u * sl - gphi * t * sl + glam * cl, gr * t + gphi * u};
}

vec3 ref_diff(const gravity_field& f, int N, int M, const vec3& r_C, const vec3& rho)
{
    const q3 rc = to_q(r_C);
    const q3 rd{rc[0] + quad(rho.x()), rc[1] + quad(rho.y()), rc[2] + quad(rho.z())};
    const q3 aD = ref_accel(f, N, M, rd), aC = ref_accel(f, N, M, rc);
    return to_d(q3{aD[0] - aC[0], aD[1] - aC[1], aD[2] - aC[2]});
}

std::string read_text(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

const std::string ggm03s_path = std::string(RELMC_SOURCE_DIR) + "/data/gravity/GGM03S.txt";

const gravity_field& ggm03s()
{
    static const gravity_field f = parse_gravity_field(read_text(ggm03s_path), "data/gravity/GGM03S.txt");
    return f;
}

// Chief positions: LEO radii, equator, mid and high latitudes, 89.9 degrees (near the pole), and the reference
// radius itself; unit directions radial, along-track, cross-track, random.
std::vector<vec3> chiefs()
{
    auto at = [](double r, double lat_deg, double lon_deg) {
        const double la = lat_deg * deg, lo = lon_deg * deg;
        return vec3(r * std::cos(la) * std::cos(lo), r * std::cos(la) * std::sin(lo), r * std::sin(la));
    };
    return {at(7.0e6, 0.0, 10.0), at(6.9e6, 33.0, -120.0), at(7.2e6, -61.0, 75.0), at(6.8e6, 89.9, 200.0),
            at(6378136.3, 12.0, 45.0)};
}
std::vector<vec3> directions(const vec3& rc, std::mt19937_64& rng)
{
    std::normal_distribution<double> nd;
    const vec3 x = rc.normalized();
    const vec3 z = x.cross(vec3(0.3, 0.5, 0.8)).normalized();
    const vec3 y = z.cross(x);
    std::vector<vec3> d{x, y, z};
    for (int k = 0; k < 3; ++k) d.push_back(vec3(nd(rng), nd(rng), nd(rng)).normalized());
    return d;
}

// A small valid file; the malformed cases edit one line of it.
const std::string mini = "# test field\n"
                         "name mini\n"
                         "mu_m3ps2 3.986004415e14\n"
                         "r_ref_m 6378136.3\n"
                         "max_degree 2\n"
                         "normalization fully_normalized\n"
                         "tide_system zero_tide\n"
                         "0 0 1.0 0.0\n"
                         "2 0 -4.84e-4 0.0 1e-11 0.0\n"
                         "2 1 -2.0e-10 1.4e-9\n"
                         "2 2 2.4e-6 -1.4e-6\n";

std::string replace_line(const std::string& text, int line_no, const std::string& with)
{
    std::istringstream in(text);
    std::string out, l;
    for (int k = 1; std::getline(in, l); ++k) out += (k == line_no ? with : l) + "\n";
    return out;
}

} // namespace

TEST(sha256, fips_180_4_and_sha256sum_vectors)
{
    // FIPS 180-4 / NIST CSRC example values ("abc", the 448-bit message, one million 'a'); the others from
    // sha256sum (GNU coreutils), chosen at the padding boundaries 55, 56, 63, 64 bytes.
    EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    EXPECT_EQ(sha256_hex(std::string(55, 'a')), "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318");
    EXPECT_EQ(sha256_hex(std::string(56, 'a')), "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
    EXPECT_EQ(sha256_hex(std::string(63, 'a')), "7d3e74a05d7db15bce4ad9ec0658ea98e3f06eeecf16b4c6fff2da457ddc2f34");
    EXPECT_EQ(sha256_hex(std::string(64, 'a')), "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb");
    EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
              "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(sha256, shipped_field_file_matches_its_readme)
{
    // `sha256sum data/gravity/GGM03S.txt`, also stated in data/gravity/README.md.
    const std::string text = read_text(ggm03s_path);
    ASSERT_FALSE(text.empty());
    EXPECT_EQ(sha256_hex(text), "649eda34a1004b13fc430e3531b546bc0965950bf5768a0840cd4db821fa2301");
    EXPECT_NE(read_text(std::string(RELMC_SOURCE_DIR) + "/data/gravity/README.md")
                  .find("649eda34a1004b13fc430e3531b546bc0965950bf5768a0840cd4db821fa2301"),
              std::string::npos);
}

TEST(gravity_field, parses_header_and_coefficients)
{
    const gravity_field f = parse_gravity_field(mini, "mini.txt");
    EXPECT_EQ(f.name, "mini");
    EXPECT_EQ(f.tide_system, "zero_tide");
    EXPECT_EQ(f.mu, 3.986004415e14);
    EXPECT_EQ(f.r_ref, 6378136.3);
    EXPECT_EQ(f.max_degree, 2);
    EXPECT_EQ(f.c_nm(2, 0), -4.84e-4);
    EXPECT_EQ(f.c_nm(2, 1), -2.0e-10);
    EXPECT_EQ(f.s_nm(2, 1), 1.4e-9);
    EXPECT_EQ(f.s_nm(2, 2), -1.4e-6);
    EXPECT_EQ(f.c_nm(1, 1), 0.0);
    // CRLF line ends, no tide_system ("unknown"), a leading '+' and extra columns.
    std::string crlf;
    for (char ch : replace_line(mini, 7, "# no tide system")) {
        if (ch == '\n') crlf += '\r';
        crlf += ch;
    }
    const gravity_field g =
        parse_gravity_field(replace_line(crlf, 11, "2 2 +2.4e-6 -1.4e-6 extra columns\r"), "crlf.txt");
    EXPECT_EQ(g.tide_system, "unknown");
    EXPECT_EQ(g.s_nm(2, 2), -1.4e-6);
    EXPECT_EQ(g.c_nm(2, 2), 2.4e-6);
}

TEST(gravity_field, malformed_files_name_their_line_and_token)
{
    struct bad {
        int line;            // line of mini to replace (0: use text as is)
        std::string with;    // its replacement
        std::string message; // expected in the error: "<source>:<line>: ..." and the token
    };
    const std::vector<bad> cases{
        {3, "# mu line removed", "bad.txt:8: missing header value mu_m3ps2 before the coefficients ('0')"},
        {4, "r_ref_m -1", "bad.txt:4: r_ref_m must be positive ('-1')"},
        {2, "name", "bad.txt:2: expected one value after the keyword ('name')"},
        {7, "max_degree 3", "bad.txt:7: repeated header keyword ('max_degree')"},
        {6, "normalization unnormalized", "bad.txt:6: only normalization fully_normalized is supported"},
        {3, "mu_m3ps2 3.986004415D+14", "bad.txt:3: mu_m3ps2: not a number ('3.986004415D+14')"},
        {9, "2 0 nan 0.0", "bad.txt:9: C: not finite ('nan')"},
        {10, "2 1 inf 0.0", "bad.txt:10: C: not finite ('inf')"},
        {10, "2 3 1e-9 0.0", "bad.txt:10: order m > degree n ('3')"},
        {10, "3 0 1e-9 0.0", "bad.txt:10: degree above max_degree 2 ('3')"},
        {10, "2 0 1e-9 0.0", "bad.txt:10: duplicate coefficient (2, 0)"},
        {10, "1 1 0.0 0.0", "bad.txt:10: coefficient (1, 1) out of order after (2, 0)"},
        {10, "2 2 2.4e-6 -1.4e-6", "bad.txt:10: missing coefficient (2, 1) before this line"},
        {11, "# last line removed", "bad.txt:10: missing coefficient (2, 2) at the end of the file"},
        {9, "2 0 -4.84e-4 1.0e-9", "bad.txt:9: S of order 0 must be 0 ('1.0e-9')"},
        {9, "2 0 -4.84e-4", "bad.txt:9: expected n m C S ('2 0 -4.84e-4')"},
        {9, "2 x -4.84e-4 0.0", "bad.txt:9: order m: not an integer ('x')"},
        {9, "2 0 -4.84e-4x 0.0", "bad.txt:9: C: not a number ('-4.84e-4x')"},
        {9, "2 0 +-4.84e-4 0.0", "bad.txt:9: C: not a number ('+-4.84e-4')"},
    };
    for (const bad& b : cases) {
        const std::string text = replace_line(mini, b.line, b.with);
        try {
            (void)parse_gravity_field(text, "bad.txt");
            ADD_FAILURE() << "accepted: " << b.with;
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find(b.message), std::string::npos)
                << "got: " << e.what() << "\nwant: " << b.message;
        }
    }
    // No coefficients at all.
    EXPECT_THROW((void)parse_gravity_field("name x\nmu_m3ps2 1\nr_ref_m 1\nmax_degree 2\n", "h.txt"),
                 std::invalid_argument);
}

TEST(gravity_field, shipped_ggm03s_parses)
{
    const gravity_field& f = ggm03s();
    EXPECT_EQ(f.name, "GGM03S");
    EXPECT_EQ(f.max_degree, 180);
    EXPECT_EQ(f.mu, 3.986004415e14);
    EXPECT_EQ(f.r_ref, 6378136.3);
    EXPECT_EQ(f.c_nm(2, 0), -4.841692638330e-04); // the source file's line "2, 0, -4.841692638330E-04, ..."
    EXPECT_EQ(f.s_nm(180, 180), -1.992132347325e-09);
    // J2 = -sqrt(5) C20 = 1.0826e-3, EGM2008's value to 4e-6 relative (constants.hpp).
    EXPECT_NEAR(-std::sqrt(5.0) * f.c_nm(2, 0) / egm2008.j2, 1.0, 1e-5);
}

TEST(gravity_field, terms_check_degree_and_order)
{
    const gravity_field& f = ggm03s();
    EXPECT_THROW((void)make_gravity_terms(f, 1, 0), std::invalid_argument);
    EXPECT_THROW((void)make_gravity_terms(f, 181, 0), std::invalid_argument);
    EXPECT_THROW((void)make_gravity_terms(f, 10, 11), std::invalid_argument);
    EXPECT_THROW((void)make_gravity_terms(f, 10, -1), std::invalid_argument);
    EXPECT_NO_THROW((void)make_gravity_terms(f, 180, 180));
}

TEST(gravity_field, degree_two_zonal_is_forces_j2)
{
    // The (2, 0) truncation against accel_j2 / daccel_j2 (forces.hpp) with J2 = -sqrt(5) C20 and the field's mu,
    // r_ref. Both are few-ulp formulas of the same function: 1e-14 for the accelerations, 1e-13 for the
    // differentials (tests/kernels/forces/test_forces.cpp's tolerance of the J2 differential).
    const gravity_field& f = ggm03s();
    const constants c{f.mu, f.r_ref, -std::sqrt(5.0) * f.c_nm(2, 0)};
    const gravity_terms g = make_gravity_terms(f, 2, 0);
    std::mt19937_64 rng(20261223);
    for (const vec3& rc : chiefs()) {
        EXPECT_LT(rel_err(gravity_field_acceleration(g, rc), accel_j2(c, rc)), 1e-14) << rc.transpose();
        for (const vec3& d : directions(rc, rng))
            for (double sep : {1.0, 1e2, 1e4, 1e6}) {
                const vec3 rho = sep * d;
                EXPECT_LT(rel_err(gravity_field_daccel(g, rc, rho), daccel_j2(c, rc, rho)), 1e-13)
                    << rc.transpose() << " rho " << rho.transpose();
            }
    }
}

TEST(gravity_field, zonal_path_equals_general_path)
{
    // Order 0 takes the zonal path (two columns); the general path with a field whose tesseral coefficients are
    // zero computes the same sums by the full recursion: equal to rounding (1e-14).
    gravity_field f = ggm03s();
    for (int n = 2; n <= f.max_degree; ++n)
        for (int m = 1; m <= n; ++m) f.c[gravity_field::index(n, m)] = f.s[gravity_field::index(n, m)] = 0.0;
    const gravity_terms zonal = make_gravity_terms(f, 20, 0), general = make_gravity_terms(f, 20, 20);
    std::mt19937_64 rng(7);
    for (const vec3& rc : chiefs()) {
        EXPECT_LT(rel_err(gravity_field_acceleration(zonal, rc), gravity_field_acceleration(general, rc)), 1e-14);
        for (const vec3& d : directions(rc, rng))
            EXPECT_LT(rel_err(gravity_field_daccel(zonal, rc, 10.0 * d), gravity_field_daccel(general, rc, 10.0 * d)),
                      1e-13);
    }
}

TEST(gravity_field, accelerations_match_quad_reference)
{
    // 20 x 20 and 70 x 70 at the chiefs, against the spherical-coordinate reference. Measured worst 1e-15 (20 x 20),
    // 2.4e-15 (70 x 70): rounding of a partly cancelling sum; 2e-14 leaves a factor 8.
    const gravity_field& f = ggm03s();
    for (const auto& [N, M] : {std::pair{20, 20}, std::pair{70, 70}, std::pair{8, 0}, std::pair{30, 5}}) {
        const gravity_terms g = make_gravity_terms(f, N, M);
        double worst = 0.0;
        for (const vec3& rc : chiefs()) {
            const double e = rel_err(gravity_field_acceleration(g, rc), to_d(ref_accel(f, N, M, to_q(rc))));
            worst = std::max(worst, e);
            EXPECT_LT(e, 2e-14) << N << "x" << M << " at " << rc.transpose();
        }
        std::printf("%d x %d acceleration: worst relative error %.3g\n", N, M, worst);
    }
}

// Tolerance of the differential, relative to the differential: the pair recursion rounds each O(rho) term to a few
// ulp; the sum over the terms cancels partly (the J2 part dominates, the rest is 1e-3 of it). Measured worst (printed
// below): 1.7e-15 (20 x 20), 1.0e-15 (J2..J6), 1.3e-14 (70 x 70, at 1000 km); 5e-14 is the "few 1e-14" required of
// the truth's differential. The naive double difference misses it by ~1e6 at 1 m (2e-8, next test): the test can
// fail.
constexpr double diff_tol = 5e-14;

TEST(gravity_field, differential_matches_quad_difference)
{
    const gravity_field& f = ggm03s();
    for (const auto& [N, M] : {std::pair{20, 20}, std::pair{6, 0}, std::pair{70, 70}}) {
        const gravity_terms g = make_gravity_terms(f, N, M);
        std::mt19937_64 rng(20261223);
        for (double sep : {1.0, 1e2, 1e4, 1e6}) {
            double worst = 0.0;
            for (const vec3& rc : chiefs())
                for (const vec3& d : directions(rc, rng)) {
                    const vec3 rho = sep * d;
                    const double e = rel_err(gravity_field_daccel(g, rc, rho), ref_diff(f, N, M, rc, rho));
                    worst = std::max(worst, e);
                    EXPECT_LT(e, diff_tol) << N << "x" << M << " r_C " << rc.transpose() << " rho " << rho.transpose();
                }
            std::printf("%d x %d differential, |rho| = %g m: worst relative error %.3g\n", N, M, sep, worst);
        }
    }
}

TEST(gravity_field, naive_difference_fails_at_one_metre)
{
    // a(r_C + rho) - a(r_C) in double loses r / rho ~ 1e7 of the 1e16: its error is ~1e-9 relative at 1 m, far
    // outside diff_tol, while the pair recursion meets it at the same points.
    const gravity_field& f = ggm03s();
    const gravity_terms g = make_gravity_terms(f, 20, 20);
    std::mt19937_64 rng(3);
    double worst_naive = 0.0, worst_pair = 0.0;
    for (const vec3& rc : chiefs())
        for (const vec3& d : directions(rc, rng)) {
            const vec3 ref = ref_diff(f, 20, 20, rc, d);
            const vec3 naive = gravity_field_acceleration(g, rc + d) - gravity_field_acceleration(g, rc);
            worst_naive = std::max(worst_naive, rel_err(naive, ref));
            worst_pair = std::max(worst_pair, rel_err(gravity_field_daccel(g, rc, d), ref));
        }
    std::printf("1 m, 20 x 20: naive difference %.3g, pair recursion %.3g\n", worst_naive, worst_pair);
    EXPECT_GT(worst_naive, 1e3 * diff_tol);
    EXPECT_LT(worst_pair, diff_tol);
}

TEST(gravity_field, lanes_equal_scalar_call)
{
    // Sixteen different lanes through the simd::vd path and through the 8-lane Eigen path against the scalar call:
    // the same operations, only the FMA contractions may differ, so 1e-14 relative (acceleration) and diff_tol's
    // rounding share (differential).
    const gravity_field& f = ggm03s();
    for (const auto& [N, M] : {std::pair{20, 20}, std::pair{6, 0}}) {
        const gravity_terms g = make_gravity_terms(f, N, M);
        constexpr std::size_t W = gravity_field_lanes_width;
        double rc[3][W], rh[3][W], ac[3][W], da[3][W], acp[3][W], dap[3][W];
        std::mt19937_64 rng(11);
        std::uniform_real_distribution<double> ud(-1.0, 1.0);
        for (std::size_t l = 0; l < W; ++l) {
            const vec3 r = (6.6e6 + 6e5 * (ud(rng) + 1.0)) * vec3(ud(rng), ud(rng), ud(rng)).normalized();
            const vec3 rho = std::pow(10.0, 3.0 * (ud(rng) + 1.0)) * vec3(ud(rng), ud(rng), ud(rng)).normalized();
            for (int j = 0; j < 3; ++j) rc[j][l] = r[j], rh[j][l] = rho[j];
        }
        gravity_field_lanes(g, rc, rh, ac, da);
        gravity_field_lanes_pack(g, rc, rh, acp, dap);
        for (std::size_t l = 0; l < W; ++l) {
            const vec3 r(rc[0][l], rc[1][l], rc[2][l]), rho(rh[0][l], rh[1][l], rh[2][l]);
            const vec3 a_s = gravity_field_acceleration(g, r), d_s = gravity_field_daccel(g, r, rho);
            EXPECT_LT(rel_err(vec3(ac[0][l], ac[1][l], ac[2][l]), a_s), 1e-14) << "lane " << l;
            EXPECT_LT(rel_err(vec3(da[0][l], da[1][l], da[2][l]), d_s), 1e-14) << "lane " << l;
            EXPECT_LT(rel_err(vec3(acp[0][l], acp[1][l], acp[2][l]), a_s), 1e-14) << "lane " << l;
            EXPECT_LT(rel_err(vec3(dap[0][l], dap[1][l], dap[2][l]), d_s), 1e-14) << "lane " << l;
        }
    }
}

TEST(gravity_field, degree_180_at_the_reference_radius)
{
    // 180 x 180 at r = R (the worst case: (R/r)^n = 1, all degrees contribute), mid latitude and 80 degrees:
    // finite, and the acceleration and the 1 m / 10 km differentials against the reference. 16000 terms, all
    // degrees of similar weight at r = R: measured worst 3.7e-15 (acceleration) and 2.6e-14 (differential, -80 deg);
    // tolerances 3e-14 and 1e-13.
    const gravity_field& f = ggm03s();
    const gravity_terms g = make_gravity_terms(f, 180, 180);
    for (double lat : {40.0, -80.0}) {
        const double la = lat * deg, lo = 1.3;
        const vec3 rc = f.r_ref * vec3(std::cos(la) * std::cos(lo), std::cos(la) * std::sin(lo), std::sin(la));
        const vec3 a = gravity_field_acceleration(g, rc);
        ASSERT_TRUE(a.allFinite());
        const double ea = rel_err(a, to_d(ref_accel(f, 180, 180, to_q(rc))));
        EXPECT_LT(ea, 3e-14) << lat;
        for (double sep : {1.0, 1e4}) {
            const vec3 rho = sep * vec3(0.3, -0.5, 0.81).normalized();
            const vec3 da = gravity_field_daccel(g, rc, rho);
            ASSERT_TRUE(da.allFinite());
            const double ed = rel_err(da, ref_diff(f, 180, 180, rc, rho));
            EXPECT_LT(ed, 1e-13) << lat << " " << sep;
            std::printf("180 x 180 at r = R, lat %g: acceleration %.3g, differential at %g m %.3g\n", lat, ea, sep, ed);
        }
    }
}

TEST(gravity_field, finite_and_continuous_at_the_pole)
{
    // Cunningham's functions have no singularity on the spin axis (the reference above has one): at x = y = 0 the
    // 20 x 20 acceleration and differential are finite and within 1e-9 of their values 1 mm off the axis (the
    // field's own change over 1 mm, ~3e-10 measured, printed).
    const gravity_terms g = make_gravity_terms(ggm03s(), 20, 20);
    for (double z : {7.0e6, -6.9e6}) {
        const vec3 pole(0.0, 0.0, z), near(1e-3, 0.0, z), rho(0.3, -0.4, 0.5);
        const vec3 a = gravity_field_acceleration(g, pole);
        ASSERT_TRUE(a.allFinite());
        const double ea = rel_err(a, gravity_field_acceleration(g, near));
        const double ed = rel_err(gravity_field_daccel(g, pole, rho), gravity_field_daccel(g, near, rho));
        std::printf("pole z = %g: 1 mm off changes the acceleration by %.3g, the differential by %.3g\n", z, ea, ed);
        EXPECT_LT(ea, 1e-9);
        EXPECT_LT(ed, 1e-9);
    }
}

TEST(gravity_field, zonal_path_is_axisymmetric)
{
    // The zonal force is evaluated on inertial axes (gravity_field.hpp): turning the position about Z by any angle
    // turns the acceleration and the differential with it, to rounding (1e-14 / diff_tol).
    const gravity_terms g = make_gravity_terms(ggm03s(), 12, 0);
    const vec3 rc(4.1e6, -2.2e6, 5.0e6), rho(30.0, -12.0, 7.0);
    for (double th : {0.3, 2.0, -1.1}) {
        const Eigen::AngleAxisd rot(th, vec3::UnitZ());
        EXPECT_LT(rel_err(gravity_field_acceleration(g, rot * rc), rot * gravity_field_acceleration(g, rc)), 1e-14);
        EXPECT_LT(rel_err(gravity_field_daccel(g, rot * rc, rot * rho), rot * gravity_field_daccel(g, rc, rho)),
                  diff_tol);
    }
}
