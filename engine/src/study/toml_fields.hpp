// The vocabulary of the study parser's sections (study.cpp, study_parameters.cpp, study_models_truth.cpp): a value
// with where it was written (field), the parser that turns a bad one into a study_error with file, line and key, a
// section's table and the keys it allows, and the readers of numbers, integers, strings, choices, lists and names.
#pragma once

#include "relmc/engine/study/domains.hpp"
#include "relmc/engine/study/study.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace relmc {

// A value in the study together with where it was written and how to name it in a message.
struct field {
    const toml::node* node = nullptr;
    toml::source_position pos{};
    std::string label; //!< "[chief] e", "[deputy] rho_m[1]", "[chief] e.count"
};

// Text of a scalar value as it would be written in TOML (nothing for arrays and tables).
inline std::optional<std::string> display(const toml::node& n)
{
    if (const auto* v = n.as_integer()) return fmt::format("{}", v->get());
    if (const auto* v = n.as_floating_point()) {
        const double d = v->get();
        if (std::isnan(d)) return std::string("nan");
        if (std::isinf(d)) return std::string(d > 0 ? "inf" : "-inf");
        // Shortest %g form that reads back to the same double: 1.2, 7e+06, -3.986e+14.
        for (int prec = 1; prec < 17; ++prec) {
            std::string t = fmt::format("{:.{}g}", d, prec);
            if (std::strtod(t.c_str(), nullptr) == d) return t;
        }
        return fmt::format("{:.17g}", d);
    }
    if (const auto* v = n.as_string()) return fmt::format("\"{}\"", v->get());
    if (const auto* v = n.as_boolean()) return std::string(v->get() ? "true" : "false");
    return std::nullopt;
}

class parser {
  public:
    parser(std::string file) : file_(std::move(file)) {}

    [[noreturn]] void fail(const field& f, const std::string& reason) const
    {
        std::string key = f.label;
        if (f.node != nullptr) {
            if (auto d = display(*f.node)) key += " = " + *d;
        }
        throw study_error(file_, static_cast<int>(f.pos.line), static_cast<int>(f.pos.column), key, reason);
    }
    [[noreturn]] void fail_at(toml::source_position pos, const std::string& key, const std::string& reason) const
    {
        throw study_error(file_, static_cast<int>(pos.line), static_cast<int>(pos.column), key, reason);
    }

    const std::string& file() const noexcept { return file_; }

  private:
    std::string file_;
};

// One section of the study: its table, where its header is, and the keys it allows.
struct section {
    const parser* p = nullptr;
    std::string name;
    const toml::table* tbl = nullptr; //!< nullptr when the section is absent
    toml::source_position pos{};

    [[nodiscard]] bool present() const noexcept { return tbl != nullptr; }

    // The key's field, or nothing when absent.
    [[nodiscard]] std::optional<field> get(std::string_view key) const
    {
        if (tbl == nullptr) return std::nullopt;
        auto it = tbl->find(key);
        if (it == tbl->end()) return std::nullopt;
        return field{&it->second, it->first.source().begin, fmt::format("[{}] {}", name, key)};
    }
    [[nodiscard]] field require(std::string_view key, std::string_view what) const
    {
        if (auto f = get(key)) return *f;
        p->fail_at(pos, fmt::format("[{}]", name), fmt::format("missing key {} ({})", key, what));
    }
    void allow_only(std::initializer_list<std::string_view> keys) const
    {
        allow_only(std::span<const std::string_view>(keys.begin(), keys.size()));
    }
    void allow_only(std::span<const std::string_view> keys) const
    {
        if (tbl == nullptr) return;
        for (auto&& [k, v] : *tbl) {
            if (std::find(keys.begin(), keys.end(), k.str()) == keys.end()) {
                std::string list;
                for (auto key : keys) list += (list.empty() ? "" : ", ") + std::string(key);
                p->fail_at(k.source().begin, fmt::format("[{}] {}", name, k.str()),
                           fmt::format("unknown key (allowed in [{}]: {})", name, list));
            }
        }
    }
};

inline field sub(const field& parent, const toml::key& k, const toml::node& n)
{
    return field{&n, k.source().begin, fmt::format("{}.{}", parent.label, k.str())};
}

inline field element(const field& parent, std::size_t idx, const toml::node& n)
{
    return field{&n, n.source().begin, fmt::format("{}[{}]", parent.label, idx)};
}

// --- scalar readers -----------------------------------------------------------------------------------------------

inline double get_number(const parser& p, const field& f)
{
    double v = 0.0;
    if (const auto* i = f.node->as_integer())
        v = static_cast<double>(i->get());
    else if (const auto* d = f.node->as_floating_point())
        v = d->get();
    else
        p.fail(f, "expected a number");
    if (!std::isfinite(v)) p.fail(f, "must be a finite number");
    return v;
}

inline std::int64_t get_integer(const parser& p, const field& f)
{
    if (const auto* i = f.node->as_integer()) return i->get();
    if (const auto* d = f.node->as_floating_point()) {
        const double v = d->get();
        if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15)
            p.fail(f, fmt::format("expected an integer (write {:.0f} without a decimal point or exponent)", v));
    }
    p.fail(f, "expected an integer");
}

inline std::uint64_t get_count(const parser& p, const field& f, std::int64_t min, std::string_view what)
{
    const std::int64_t v = get_integer(p, f);
    if (v < min) p.fail(f, fmt::format("{} must be >= {}", what, min));
    return static_cast<std::uint64_t>(v);
}

inline std::string get_string(const parser& p, const field& f)
{
    if (const auto* s = f.node->as_string()) return s->get();
    p.fail(f, "expected a string");
}

inline bool get_bool(const parser& p, const field& f)
{
    if (const auto* b = f.node->as_boolean()) return b->get();
    p.fail(f, "expected true or false");
}

template <class Choices>
std::string get_choice(const parser& p, const field& f, const Choices& choices, std::string_view what)
{
    const std::string s = get_string(p, f);
    std::string list;
    for (const auto& c : choices) {
        if (s == c) return s;
        list += (list.empty() ? "" : ", ") + fmt::format("\"{}\"", c);
    }
    p.fail(f, fmt::format("unknown {} (expected one of {})", what, list));
}

inline const toml::array& get_array(const parser& p, const field& f, std::string_view what)
{
    const auto* a = f.node->as_array();
    if (a == nullptr) p.fail(f, fmt::format("expected a list of {}", what));
    if (a->empty()) p.fail(f, fmt::format("the list of {} is empty", what));
    return *a;
}

// --- domains (domains.hpp), in file units ------------------------------------------------------------------

// Value of a field in file units, checked against its domain.
inline double get_in_domain(const parser& p, const field& f, const value_domain& d)
{
    const double v = get_number(p, f);
    if (!d.contains(v)) p.fail(f, d.reason());
    return v;
}

template <class Id, class FromName, class Names>
std::vector<Id> parse_names(const parser& p, const field& f, FromName from_name, Names names, std::string_view what)
{
    const toml::array& arr = get_array(p, f, fmt::format("{} names", what));
    std::vector<Id> out;
    for (std::size_t j = 0; j < arr.size(); ++j) {
        const field el = element(f, j, *arr.get(j));
        const std::string s = get_string(p, el);
        const auto id = from_name(s);
        if (!id) p.fail(el, fmt::format("unknown {} (known: {})", what, names()));
        if (std::find(out.begin(), out.end(), *id) != out.end()) p.fail(el, fmt::format("{} listed twice", what));
        out.push_back(*id);
    }
    return out;
}

// An option value: a number in the option's domain; a switch (models.hpp) may also be written true / false, a choice

} // namespace relmc
