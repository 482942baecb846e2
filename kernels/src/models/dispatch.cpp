// Dispatch to a registered model or rule (models.hpp): the model's chief inputs computed, its options defaulted,
// its kernel called. The engine never re-implements a formula: it calls these.
#include "relmc/kernels/core/models.hpp"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>

namespace relmc {

std::vector<double> default_options(const model_entry& m)
{
    std::vector<double> v;
    for (const model_option& o : m.options) v.push_back(o.default_value);
    return v;
}

std::optional<std::size_t> option_index(const model_entry& m, std::string_view name) noexcept
{
    for (std::size_t q = 0; q < m.options.size(); ++q)
        if (m.options[q].name == name) return q;
    return std::nullopt;
}

bool option_allows(const model_option& o, double v) noexcept
{
    return v >= o.min && v <= o.max && (!o.whole || std::floor(v) == v);
}

std::optional<double> choice_value(const model_option& o, std::string_view name) noexcept
{
    for (std::size_t k = 0; k < o.choices.size(); ++k)
        if (o.choices[k] == name) return static_cast<double>(k);
    return std::nullopt;
}

std::string_view choice_name(const model_option& o, double v) noexcept
{
    if (!(v >= 0.0 && v < static_cast<double>(o.choices.size())) || std::floor(v) != v) return {};
    return o.choices[static_cast<std::size_t>(v)];
}

std::string option_value_text(const model_option& o, double v)
{
    if (o.is_choice()) return std::string(choice_name(o, v));
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v); // shortest text that reads back to v
    return std::string(buf, r.ptr);
}

std::string option_names(const model_entry& m)
{
    std::string s;
    for (const model_option& o : m.options) (s += s.empty() ? "" : ", ") += o.name;
    return s.empty() ? std::string("none") : s;
}

void predict_batch_times(const model_entry& m, const constants& c, soa_cview chief0, soa_cview rel0,
                         std::span<const double> t, std::span<double> out, std::span<const double> options,
                         soa_cview lane_inputs)
{
    const std::size_t n = rel0.n;
    // The chief inputs the model asks for, each from its transform kernel: storage for all, then views on it.
    std::vector<double> derived(6 * n * m.chief_inputs.size());
    std::vector<soa_cview> views;
    views.reserve(m.chief_inputs.size());
    for (std::size_t q = 0; q < m.chief_inputs.size(); ++q) {
        const soa_view v{std::span<double>(derived).subspan(6 * n * q, 6 * n), n};
        m.chief_inputs[q]->kernel(c, chief0, v);
        views.emplace_back(v);
    }
    std::vector<double> defaults;
    if (options.empty() && !m.options.empty()) {
        defaults = default_options(m);
        options = defaults;
    }
    assert(options.size() == m.options.size());
    assert(lane_inputs.data.empty() || (lane_inputs.n == rel0.n && lane_inputs.data.size() >= m.needs.size() * rel0.n));
    m.kernel(model_batch{c, chief0, views, rel0, options, lane_inputs}, t, out);
}

void predict_batch(const model_entry& m, const constants& c, soa_cview chief0, soa_cview rel0, double t, soa_view out,
                   std::span<const double> options, soa_cview lane_inputs)
{
    // One time: the multi-time layout (6 k + j) n + i at k = 0 is the 6 x n layout (the kernels read a block's lanes
    // before they write it, so out may alias rel0).
    predict_batch_times(m, c, chief0, rel0, std::span<const double>(&t, 1), out.data, options, lane_inputs);
}

state6 predict(const model_entry& m, const constants& c, const elements& chief0, const state6& rel0_H, double t,
               std::span<const double> options, std::span<const double> lane_inputs)
{
    double chief[6], rel[6], out[6];
    set_lane_elements(soa_view{chief, 1}, 0, chief0);
    set_lane6(soa_view{rel, 1}, 0, rel0_H);
    predict_batch_times(m, c, soa_cview{chief, 1}, soa_cview{rel, 1}, std::span<const double>(&t, 1), out, options,
                        soa_cview{lane_inputs, 1});
    state6 r;
    for (int j = 0; j < 6; ++j) r[j] = out[j];
    return r;
}

state6 initialize(const rule_entry& r, const constants& c, const elements& chief, const state6& rel_H,
                  const rule_params& p)
{
    return r.kernel(c, chief, rel_H, p);
}

} // namespace relmc
