// Reproducible sampling: counter-based draws (Philox), Latin hypercube by keyed permutation, Sobol with Owen
// scrambling. See sampling.hpp for the definitions.
#include "relmc/engine/sampling/sampling.hpp"

#include <Random123/philox.h>

#include <algorithm>
#include <bit>
#include <cmath>

namespace relmc {

namespace {

// Stream tags: the second key word of the Philox generator, one per use, so that no two uses share numbers.
constexpr std::uint64_t tag_random = 0x72616e646f6d0001ULL; // "random"
constexpr std::uint64_t tag_lhs_jitter = 0x6c68736a69740002ULL;
constexpr std::uint64_t tag_lhs_perm = 0x6c68737065720003ULL;
constexpr std::uint64_t tag_sobol = 0x736f626f6c000004ULL;

std::uint64_t philox_word(std::uint64_t k0, std::uint64_t k1, std::uint64_t c0, std::uint64_t c1,
                          std::uint64_t c2) noexcept
{
    using rng = r123::Philox4x64;
    const rng::ctr_type ctr = {{c0, c1, c2, 0}};
    const rng::key_type key = {{k0, k1}};
    return rng{}(ctr, key).v[0];
}

// Clamp into the open interval (0, 1) that the quantile functions need.
double open01(double u) noexcept
{
    return std::clamp(u, 0x1p-54, 1.0 - 0x1p-53);
}

// 64-bit finalizer of SplitMix64 (Steele, Lea & Flood 2014): a fast bijective mixer, used where a hash of a few
// words is needed per bit (Owen scrambling) and Philox would be needlessly slow.
constexpr std::uint64_t mix64(std::uint64_t z) noexcept
{
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

// --- Sobol direction numbers ------------------------------------------------------------------------------------
// S. Joe and F. Y. Kuo, "Constructing Sobol sequences with better two-dimensional projections", SIAM J. Sci.
// Comput. 30, 2635-2654 (2008); file new-joe-kuo-6.21201 (https://web.maths.unsw.edu.au/~fkuo/sobol/), rows for
// dimensions 2..16: degree s of the primitive polynomial, its coefficients a, initial direction integers m_1..m_s.
// Dimension 1 is the van der Corput sequence (all m = 1, no recurrence).
struct jk_row {
    unsigned s;
    unsigned a;
    std::array<unsigned, 6> m;
};
constexpr std::array<jk_row, sobol_max_dims - 1> joe_kuo{{
    {1, 0, {1}},
    {2, 1, {1, 3}},
    {3, 1, {1, 3, 1}},
    {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}},
    {4, 4, {1, 3, 5, 13}},
    {5, 2, {1, 1, 5, 5, 17}},
    {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}},
    {5, 11, {1, 1, 5, 1, 1}},
    {5, 13, {1, 1, 1, 3, 11}},
    {5, 14, {1, 3, 5, 5, 31}},
    {6, 1, {1, 3, 3, 9, 7, 49}},
    {6, 13, {1, 1, 1, 15, 21, 21}},
    {6, 16, {1, 3, 1, 13, 27, 49}},
}};

using direction_table = std::array<std::array<std::uint32_t, 32>, sobol_max_dims>;

// V_b = m_b 2^(32-b) for b <= s, then the Bratley-Fox recurrence
// V_b = V_{b-s} ^ (V_{b-s} >> s) ^ sum_{k=1}^{s-1} a_k V_{b-k}, with a_k bit (s-1-k) of a.
constexpr direction_table make_directions() noexcept
{
    direction_table v{};
    for (unsigned b = 0; b < 32; ++b) v[0][b] = std::uint32_t{1} << (31 - b);
    for (unsigned d = 1; d < sobol_max_dims; ++d) {
        const jk_row& r = joe_kuo[d - 1];
        auto& V = v[d];
        for (unsigned b = 0; b < 32; ++b) {
            if (b < r.s) {
                V[b] = static_cast<std::uint32_t>(r.m[b]) << (31 - b);
                continue;
            }
            std::uint32_t x = V[b - r.s] ^ (V[b - r.s] >> r.s);
            for (unsigned k = 1; k < r.s; ++k)
                if ((r.a >> (r.s - 1 - k)) & 1U) x ^= V[b - k];
            V[b] = x;
        }
    }
    return v;
}
constexpr direction_table directions = make_directions();

} // namespace

const std::array<std::uint32_t, 32>& sobol_directions(unsigned dim) noexcept
{
    return directions[dim];
}

std::uint32_t sobol_u32(std::uint64_t k, unsigned dim) noexcept
{
    // Gray-code order (Antonov & Saleev 1979): point k is the XOR of V_b over the set bits b of gray(k).
    std::uint64_t g = k ^ (k >> 1);
    std::uint32_t x = 0;
    const auto& V = directions[dim];
    for (unsigned b = 0; g != 0 && b < 32; ++b, g >>= 1)
        if (g & 1U) x ^= V[b];
    return x;
}

std::uint32_t owen_scramble(std::uint32_t x, std::uint64_t key) noexcept
{
    // Digit at depth j (j = 0 is the most significant) is flipped by a random bit chosen by the node of the binary
    // tree it hangs from: the j digits above it (the prefix) and j. (prefix << 6 | j) is unique per node.
    std::uint32_t out = 0;
    for (unsigned depth = 0; depth < 32; ++depth) {
        const unsigned b = 31 - depth;
        const std::uint64_t prefix = depth == 0 ? 0 : (static_cast<std::uint64_t>(x) >> (b + 1));
        const std::uint64_t h = mix64(key ^ mix64((prefix << 6) | depth));
        const std::uint32_t bit = ((x >> b) ^ static_cast<std::uint32_t>(h)) & 1U;
        out |= bit << b;
    }
    return out;
}

std::uint64_t keyed_permutation(std::uint64_t k, std::uint64_t n, std::uint64_t key0, std::uint64_t key1) noexcept
{
    if (n <= 1) return 0;
    // Balanced Feistel network on 2 h bits, 2^(2h) >= n, cycle-walked: re-encrypt until the value falls in [0, n).
    // A Feistel network is a bijection for any round function, and cycle walking restricts a bijection of a
    // superset to a bijection of [0, n). The domain is < 4 n, so a walk takes fewer than 4 steps on average.
    const unsigned bits = static_cast<unsigned>(std::bit_width(n - 1));
    const unsigned h = (bits + 1) / 2;
    const std::uint64_t mask = (std::uint64_t{1} << h) - 1;
    // Round keys from (key0, key1) by Philox once; the round function is the SplitMix64 finalizer of
    // (round key ^ right half), a fast well-mixing hash (Philox per round made LHS draws 4x slower).
    using rng = r123::Philox4x64;
    const rng::ctr_type rk = rng{}(rng::ctr_type{{0x4665697374656cULL, 0, 0, 0}}, rng::key_type{{key0, key1}});
    std::uint64_t x = k;
    do {
        std::uint64_t left = x >> h;
        std::uint64_t right = x & mask;
        for (std::size_t round = 0; round < 4; ++round) {
            const std::uint64_t f = mix64(rk.v[round] ^ right) & mask;
            const std::uint64_t next = left ^ f;
            left = right;
            right = next;
        }
        x = (left << h) | right;
    } while (x >= n);
    return x;
}

double philox_u01(std::uint64_t k0, std::uint64_t k1, std::uint64_t c0, std::uint64_t c1, std::uint64_t c2) noexcept
{
    // 52 random bits plus one half: exactly representable, so u lies in [2^-53, 1 - 2^-53], never 0 or 1.
    const std::uint64_t w = philox_word(k0, k1, c0, c1, c2);
    return (static_cast<double>(w >> 12) + 0.5) * 0x1p-52;
}

double unit_draw(const study& st, std::uint64_t k, param_id id)
{
    const auto p = static_cast<std::uint64_t>(index(id));
    switch (st.method) {
    case sampling_method::random:
        return philox_u01(st.seed, tag_random, k, p, 0);
    case sampling_method::lhs: {
        const std::uint64_t stratum = keyed_permutation(k, st.samples, st.seed ^ mix64(p), tag_lhs_perm);
        const double v = philox_u01(st.seed, tag_lhs_jitter, k, p, 0);
        const auto n = static_cast<double>(st.samples);
        const auto j = static_cast<double>(stratum);
        double u = open01((j + v) / n);
        // Rounding of (j + v) / n can land on the stratum's upper edge; step back inside so that floor(u n) = j.
        while (std::floor(u * n) > j) u = std::nextafter(u, 0.0);
        while (std::floor(u * n) < j) u = std::nextafter(u, 1.0);
        return u;
    }
    case sampling_method::sobol: {
        const auto it = std::find(st.random.begin(), st.random.end(), id);
        const auto dim = static_cast<unsigned>(it - st.random.begin());
        const std::uint32_t x = sobol_u32(k, dim);
        if (!st.scramble) return (static_cast<double>(x) + 0.5) * 0x1p-32;
        const std::uint64_t key = philox_word(st.seed, tag_sobol, dim, 0, 0);
        const std::uint32_t y = owen_scramble(x, key);
        // The digits below 2^-32 of a nested-uniform scrambled point are uniform and independent: 21 more bits.
        const std::uint64_t low = mix64(key ^ mix64((static_cast<std::uint64_t>(x) << 6) | 32U)) >> 43;
        return open01((static_cast<double>(y) * 0x1p21 + static_cast<double>(low)) * 0x1p-53);
    }
    }
    return 0.5;
}

std::vector<std::size_t> sweep_coordinates(const study& st, std::uint64_t g)
{
    std::vector<std::size_t> c(st.swept.size());
    for (std::size_t j = st.swept.size(); j-- > 0;) {
        const auto n = static_cast<std::uint64_t>(st.param(st.swept[j]).values.size());
        c[j] = static_cast<std::size_t>(g % n);
        g /= n;
    }
    return c;
}

sample_values draw_sample(const study& st, std::uint64_t i)
{
    sample_values s;
    s.index = i;
    s.sweep_point = i / st.samples;
    s.draw = i % st.samples;

    for (const param_info& param : param_catalogue()) {
        const parameter& prm = st.param(param.id);
        double v = param.default_value;
        if (prm.present && prm.kind == param_kind::fixed) v = prm.values.front();
        if (prm.present && prm.random()) v = prm.quantile(unit_draw(st, s.draw, param.id));
        s.value[index(param.id)] = v;
    }
    const auto coords = sweep_coordinates(st, s.sweep_point);
    for (std::size_t j = 0; j < st.swept.size(); ++j)
        s.value[index(st.swept[j])] = st.param(st.swept[j]).values[coords[j]];

    // Orbit size: a from the perigee altitude when the study gave hp_m, and hp from a otherwise.
    const double e = s[param_id::e];
    if (st.chief_by_perigee_altitude)
        s.value[index(param_id::a)] = (st.consts.r_e + s[param_id::hp]) / (1.0 - e);
    else
        s.value[index(param_id::hp)] = s[param_id::a] * (1.0 - e) - st.consts.r_e;

    s.chief = elements{s[param_id::a], e, s[param_id::i], s[param_id::raan], s[param_id::argp], s[param_id::f]};
    constexpr std::array<param_id, 6> comps{param_id::x,  param_id::y,  param_id::z,
                                            param_id::vx, param_id::vy, param_id::vz};
    for (std::size_t j = 0; j < 6; ++j) {
        s.deputy_H[static_cast<Eigen::Index>(j)] = s[comps[j]];
        s.deputy_given[j] = st.param(comps[j]).present;
    }
    s.velocity = st.deputy_velocity;
    for (const rule_input_info& q : rule_inputs) s.rule[q.id] = s[param_of(q.id)];
    return s;
}

void draw_samples(const study& st, std::uint64_t first, std::span<sample_values> out)
{
    for (std::size_t j = 0; j < out.size(); ++j) out[j] = draw_sample(st, first + j);
}

spacecraft_pair spacecraft_of(const sample_values& s) noexcept
{
    return {s[param_id::cd_chief], s[param_id::cd_deputy], s[param_id::cr_chief], s[param_id::cr_deputy]};
}

double chief_period(const sample_values& s, const constants& c) noexcept
{
    return two_pi / mean_motion(s.chief.a, c.mu);
}

std::vector<double> output_times(const study& st, const sample_values& s)
{
    if (st.time.explicit_times) return st.time.t_s;
    const double period = chief_period(s, st.consts);
    const std::uint64_t n = st.time.orbits * st.time.points_per_orbit;
    std::vector<double> t(n + 1);
    for (std::uint64_t k = 0; k <= n; ++k)
        t[k] = period * static_cast<double>(k) / static_cast<double>(st.time.points_per_orbit);
    return t;
}

} // namespace relmc
