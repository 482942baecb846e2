// Gravity-field coefficient files (parse_gravity_field), their truncation for the kernel (make_gravity_terms) and the
// scalar and test entry points of the lane kernel force_gravity_field.hpp. Equations: gravity_field.hpp.
#include "relmc/kernels/forces/gravity_field.hpp"

// GCC 12's false -Wmaybe-uninitialized inside avx512fintrin.h where Eigen's packet sqrt is inlined (see forces.cpp).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif

#include "forces/force_gravity_field.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace relmc {

namespace {

// ---- parser -----------------------------------------------------------------------------------------------------

struct line_reader {
    std::string_view source;
    std::size_t line_no = 0;

    [[noreturn]] void fail(const std::string& what, std::string_view token) const
    {
        throw std::invalid_argument(std::string(source) + ":" + std::to_string(line_no) + ": " + what + " ('" +
                                    std::string(token) + "')");
    }

    [[nodiscard]] double number(std::string_view tok, const char* what) const
    {
        double v = 0.0;
        // from_chars takes no leading '+', which strtod and the published tables allow.
        const std::string_view t = tok.size() > 1 && tok[0] == '+' && tok[1] != '-' ? tok.substr(1) : tok;
        const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || p != t.data() + t.size()) fail(std::string(what) + ": not a number", tok);
        if (!std::isfinite(v)) fail(std::string(what) + ": not finite", tok);
        return v;
    }

    [[nodiscard]] int integer(std::string_view tok, const char* what) const
    {
        int v = 0;
        const auto [p, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
        if (ec != std::errc() || p != tok.data() + tok.size()) fail(std::string(what) + ": not an integer", tok);
        return v;
    }
};

// Blank- or tab-separated tokens of a line.
std::vector<std::string_view> tokens_of(std::string_view line)
{
    std::vector<std::string_view> out;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        std::size_t j = i;
        while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
        if (j > i) out.push_back(line.substr(i, j - i));
        i = j;
    }
    return out;
}

// (n, m) after key in the file's order: (n, m+1), or (n+1, 0) after the sectoral one.
std::pair<int, int> next_key(std::pair<int, int> key) noexcept
{
    return key.second < key.first ? std::pair{key.first, key.second + 1} : std::pair{key.first + 1, 0};
}

std::string key_text(std::pair<int, int> k)
{
    std::string s = "("; // appended piecewise: GCC 12 warns falsely (-Wrestrict) on "(" + std::to_string(..)
    s += std::to_string(k.first);
    s += ", ";
    s += std::to_string(k.second);
    s += ")";
    return s;
}

// ---- normalization ratios of gravity_field.hpp -----------------------------------------------------------------

double alpha_nm(int n, int m) noexcept
{
    const double dn = n, dm = m;
    return std::sqrt((2 * dn - 1) * (2 * dn + 1) / ((dn - dm) * (dn + dm)));
}
double beta_nm(int n, int m) noexcept
{
    if (n < m + 2) return 0.0;
    const double dn = n, dm = m;
    return std::sqrt((2 * dn + 1) * (dn + dm - 1) * (dn - dm - 1) / ((2 * dn - 3) * (dn + dm) * (dn - dm)));
}
double sectoral_factor(int m) noexcept
{
    return m == 1 ? std::sqrt(3.0) : std::sqrt((2.0 * m + 1) / (2.0 * m));
}
double a_factor(int n, int m) noexcept
{
    const double dn = n, dm = m, f = (2 * dn + 1) / (2 * dn + 3);
    return m == 0 ? std::sqrt((dn + 1) * (dn + 2) * f / 2) : 0.5 * std::sqrt((dn + dm + 1) * (dn + dm + 2) * f);
}
double b_factor(int n, int m) noexcept // m >= 1
{
    const double dn = n, dm = m, f = (2 * dn + 1) / (2 * dn + 3);
    return m == 1 ? std::sqrt((dn + 1) * dn * f / 2) : 0.5 * std::sqrt((dn - dm + 2) * (dn - dm + 1) * f);
}
double c_factor(int n, int m) noexcept
{
    const double dn = n, dm = m;
    return std::sqrt((dn + dm + 1) * (dn - dm + 1) * (2 * dn + 1) / (2 * dn + 3));
}

// The acceleration factors of element (k, j) = (n + 1, j) for the truncation (N, M), gravity_field.hpp.
void fill_sums(const gravity_field& f, int N, int M, int k, int j, double scale, gravity_term_row& row) noexcept
{
    const int n = k - 1;
    if (n < 2 || n > N) return;
    const int top = std::min(n, M);
    double Ca = 0, Sa = 0, Cb = 0, Sb = 0, Cc = 0, Sc = 0;
    if (j - 1 >= 0 && j - 1 <= top) {
        const double a = a_factor(n, j - 1) * scale;
        Ca = a * f.c_nm(n, j - 1);
        Sa = a * f.s_nm(n, j - 1);
    }
    if (j + 1 <= top) {
        const double b = b_factor(n, j + 1) * scale;
        Cb = b * f.c_nm(n, j + 1);
        Sb = b * f.s_nm(n, j + 1);
    }
    if (j <= top) {
        const double c = c_factor(n, j) * scale;
        Cc = c * f.c_nm(n, j);
        Sc = c * f.s_nm(n, j);
    }
    row.p[0] = -Ca + Cb;
    row.p[1] = -Sa + Sb;
    row.p[2] = Sa + Sb;
    row.p[3] = -Ca - Cb;
    row.p[4] = -Cc;
    row.p[5] = -Sc;
}

template <class T, std::size_t W>
void lanes_through(const gravity_terms& g, const double (&r_C)[3][gravity_field_lanes_width],
                   const double (&rho)[3][gravity_field_lanes_width], double (&a_C)[3][gravity_field_lanes_width],
                   double (&da)[3][gravity_field_lanes_width]) noexcept
{
    for (std::size_t i0 = 0; i0 < gravity_field_lanes_width; i0 += W) {
        T rc[3], rh[3], ac[3], d[3];
        for (std::size_t j = 0; j < 3; ++j) {
            for (std::size_t l = 0; l < W; ++l) {
                rc[j][l] = r_C[j][i0 + l];
                rh[j][l] = rho[j][i0 + l];
            }
            ac[j] = T(0.0 * rc[j]);
            d[j] = ac[j];
        }
        add_gravity_field<T>(g, rc, rh, ac, d);
        for (std::size_t j = 0; j < 3; ++j)
            for (std::size_t l = 0; l < W; ++l) {
                a_C[j][i0 + l] = ac[j][l];
                da[j][i0 + l] = d[j][l];
            }
    }
}

} // namespace

namespace {

// The reader of one coefficient file's lines: the header's keywords, then the coefficient lines in their order.
class field_file_reader {
  public:
    explicit field_file_reader(std::string_view source_name) : rd_{source_name, 0} {}

    line_reader& lines() noexcept { return rd_; }

    // One non-empty, non-comment line of tokens tok.
    void read(const std::vector<std::string_view>& tok, std::string_view line)
    {
        const std::string_view key = tok[0];
        const bool is_keyword = key == "name" || key == "mu_m3ps2" || key == "r_ref_m" || key == "max_degree" ||
                                key == "normalization" || key == "tide_system";
        if (!in_coefficients_ && is_keyword) {
            header_value(tok, line);
            return;
        }
        if (!in_coefficients_) start_coefficients(key);
        coefficient(tok, line);
    }

    // The field, after the last line: every coefficient to (max_degree, max_degree) read.
    gravity_field finish()
    {
        if (!in_coefficients_) rd_.fail("no coefficient lines", "end of file");
        if (!last_ || *last_ != std::pair{f_.max_degree, f_.max_degree}) {
            const std::pair<int, int> want = (last_ && last_->first >= 2) ? next_key(*last_) : std::pair{2, 0};
            rd_.line_no = last_line_no_;
            rd_.fail("missing coefficient " + key_text(want) + " at the end of the file", last_line_token_);
        }
        return std::move(f_);
    }

  private:
    // A header keyword and its value, each keyword once.
    void header_value(const std::vector<std::string_view>& tok, std::string_view line)
    {
        const std::string_view key = tok[0];
        if (tok.size() != 2) rd_.fail("expected one value after the keyword", line);
        const std::string_view val = tok[1];
        auto once = [&](bool seen) {
            if (seen) rd_.fail("repeated header keyword", key);
        };
        if (key == "name") {
            once(have_name_);
            have_name_ = true;
            f_.name = std::string(val);
        } else if (key == "mu_m3ps2") {
            once(mu_.has_value());
            mu_ = rd_.number(val, "mu_m3ps2");
            if (!(*mu_ > 0)) rd_.fail("mu_m3ps2 must be positive", val);
        } else if (key == "r_ref_m") {
            once(r_ref_.has_value());
            r_ref_ = rd_.number(val, "r_ref_m");
            if (!(*r_ref_ > 0)) rd_.fail("r_ref_m must be positive", val);
        } else if (key == "max_degree") {
            once(max_degree_.has_value());
            max_degree_ = rd_.integer(val, "max_degree");
            if (*max_degree_ < 2 || *max_degree_ > max_file_degree)
                rd_.fail("max_degree must be in [2, " + std::to_string(max_file_degree) + "]", val);
        } else if (key == "normalization") {
            once(have_norm_);
            have_norm_ = true;
            if (val != "fully_normalized") rd_.fail("only normalization fully_normalized is supported", val);
        } else { // tide_system
            once(have_tide_);
            have_tide_ = true;
            f_.tide_system = std::string(val);
        }
    }

    // The first coefficient line: the header must be complete; the coefficient arrays sized.
    void start_coefficients(std::string_view key)
    {
        const char* missing = !have_name_    ? "name"
                              : !mu_         ? "mu_m3ps2"
                              : !r_ref_      ? "r_ref_m"
                              : !max_degree_ ? "max_degree"
                              : !have_norm_  ? "normalization"
                                             : nullptr;
        if (missing != nullptr)
            rd_.fail(std::string("missing header value ") + missing + " before the coefficients", key);
        in_coefficients_ = true;
        f_.mu = *mu_;
        f_.r_ref = *r_ref_;
        f_.max_degree = *max_degree_;
        const std::size_t size = gravity_field::index(f_.max_degree, f_.max_degree) + 1;
        f_.c.assign(size, 0.0);
        f_.s.assign(size, 0.0);
    }

    // "n m C S": in order, none missing from degree 2 on, S = 0 at order 0.
    void coefficient(const std::vector<std::string_view>& tok, std::string_view line)
    {
        if (tok.size() < 4) rd_.fail("expected n m C S", line);
        const int n = rd_.integer(tok[0], "degree n");
        const int m = rd_.integer(tok[1], "order m");
        if (n < 0 || m < 0) rd_.fail("negative degree or order", n < 0 ? tok[0] : tok[1]);
        if (n > f_.max_degree) rd_.fail("degree above max_degree " + std::to_string(f_.max_degree), tok[0]);
        if (m > n) rd_.fail("order m > degree n", tok[1]);
        const std::pair<int, int> k{n, m};
        if (last_) {
            if (k == *last_) rd_.fail("duplicate coefficient " + key_text(k), line);
            if (k < *last_) rd_.fail("coefficient " + key_text(k) + " out of order after " + key_text(*last_), line);
        }
        if (n >= 2) {
            const std::pair<int, int> want = (last_ && last_->first >= 2) ? next_key(*last_) : std::pair{2, 0};
            if (k != want) rd_.fail("missing coefficient " + key_text(want) + " before this line", line);
        }
        const double C = rd_.number(tok[2], "C");
        const double S = rd_.number(tok[3], "S");
        if (m == 0 && S != 0.0) rd_.fail("S of order 0 must be 0", tok[3]);
        f_.c[gravity_field::index(n, m)] = C;
        f_.s[gravity_field::index(n, m)] = S;
        last_ = k;
        last_line_token_ = line;
        last_line_no_ = rd_.line_no;
    }

    line_reader rd_;
    gravity_field f_;
    std::optional<double> mu_, r_ref_;
    std::optional<int> max_degree_;
    bool have_name_ = false, have_norm_ = false, have_tide_ = false, in_coefficients_ = false;
    std::optional<std::pair<int, int>> last_; // last (n, m) read
    std::string_view last_line_token_;
    std::size_t last_line_no_ = 0;
};

} // namespace

gravity_field parse_gravity_field(std::string_view text, std::string_view source_name)
{
    field_file_reader reader(source_name);
    std::size_t pos = 0;
    while (pos <= text.size()) {
        std::size_t eol = text.find('\n', pos);
        if (eol == std::string_view::npos) eol = text.size();
        std::string_view line = text.substr(pos, eol - pos);
        pos = eol + 1;
        ++reader.lines().line_no;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        const std::vector<std::string_view> tok = tokens_of(line);
        if (!tok.empty() && tok[0].front() != '#') reader.read(tok, line);
        if (eol == text.size()) break;
    }
    return reader.finish();
}

gravity_terms make_gravity_terms(const gravity_field& field, int degree, int order)
{
    if (degree < 2 || degree > field.max_degree)
        throw std::invalid_argument("gravity field " + field.name + ": degree " + std::to_string(degree) +
                                    " outside [2, " + std::to_string(field.max_degree) + "]");
    if (order < 0 || order > degree)
        throw std::invalid_argument("gravity field " + field.name + ": order " + std::to_string(order) +
                                    " outside [0, degree " + std::to_string(degree) + "]");
    gravity_terms g;
    g.degree = degree;
    g.order = order;
    g.mu = field.mu;
    g.r_ref = field.r_ref;
    const double scale = field.mu / (field.r_ref * field.r_ref); // GM / R^2
    const int N = degree, M = order, N1 = degree + 1;
    auto column_row = [&](int k, int j) {
        gravity_term_row r;
        r.alpha = k == j ? sectoral_factor(j) : alpha_nm(k, j);
        r.beta = k == j ? 0.0 : beta_nm(k, j);
        return r;
    };
    // Column 0.
    for (int k = 0; k <= N1; ++k) {
        gravity_term_row r = k == 0 ? gravity_term_row{} : column_row(k, 0);
        fill_sums(field, N, M, k, 0, scale, r);
        g.rows.push_back(r);
    }
    if (M == 0) {
        // The T column (order 1 recursion); p0 = -a_n0 Cbar_n0 GM/R^2 for n = k - 1.
        for (int k = 1; k <= N1; ++k) {
            gravity_term_row r = column_row(k, 1);
            const int n = k - 1;
            if (n >= 2) r.p[0] = -a_factor(n, 0) * scale * field.c_nm(n, 0);
            g.rows.push_back(r);
        }
        return g;
    }
    for (int j = 1; j <= M + 1; ++j)
        for (int k = j; k <= N1; ++k) {
            gravity_term_row r = column_row(k, j);
            fill_sums(field, N, M, k, j, scale, r);
            g.rows.push_back(r);
        }
    return g;
}

vec3 gravity_field_acceleration(const gravity_terms& g, const vec3& r_F) noexcept
{
    const double rc[3] = {r_F.x(), r_F.y(), r_F.z()};
    const double rh[3] = {0.0, 0.0, 0.0};
    double ac[3] = {}, da[3] = {};
    add_gravity_field<double>(g, rc, rh, ac, da);
    return {ac[0], ac[1], ac[2]};
}

vec3 gravity_field_daccel(const gravity_terms& g, const vec3& r_C_F, const vec3& rho_F) noexcept
{
    const double rc[3] = {r_C_F.x(), r_C_F.y(), r_C_F.z()};
    const double rh[3] = {rho_F.x(), rho_F.y(), rho_F.z()};
    double ac[3] = {}, da[3] = {};
    add_gravity_field<double>(g, rc, rh, ac, da);
    return {da[0], da[1], da[2]};
}

[[gnu::flatten]] void gravity_field_lanes(const gravity_terms& g, const double (&r_C_F)[3][gravity_field_lanes_width],
                                          const double (&rho_F)[3][gravity_field_lanes_width],
                                          double (&a_C_F)[3][gravity_field_lanes_width],
                                          double (&da_F)[3][gravity_field_lanes_width]) noexcept
{
    static_assert(gravity_field_lanes_width == simd::width);
    constexpr std::size_t W = simd::width;
    simd::vd rc[3], rh[3], ac[3], da[3];
    for (std::size_t j = 0; j < 3; ++j) {
        rc[j] = simd::load(r_C_F[j], W);
        rh[j] = simd::load(rho_F[j], W);
        ac[j] = simd::vd(0.0);
        da[j] = simd::vd(0.0);
    }
    add_gravity_field<simd::vd>(g, rc, rh, ac, da);
    for (std::size_t j = 0; j < 3; ++j) {
        simd::store(a_C_F[j], ac[j], W);
        simd::store(da_F[j], da[j], W);
    }
}

void gravity_field_lanes_pack(const gravity_terms& g, const double (&r_C_F)[3][gravity_field_lanes_width],
                              const double (&rho_F)[3][gravity_field_lanes_width],
                              double (&a_C_F)[3][gravity_field_lanes_width],
                              double (&da_F)[3][gravity_field_lanes_width]) noexcept
{
    lanes_through<pack, pack_width>(g, r_C_F, rho_F, a_C_F, da_F);
}

} // namespace relmc
