// The registry (models.hpp): unique names that round-trip, complete entries, and the inputs a model may ask for
// beyond (constants, osculating chief, relative state, t): derived chief elements (chief_transform) and options
// reach the kernel in declaration order, computed by the dispatch.
#include "relmc/kernels/core/models.hpp"

#include "relmc/kernels/models/cw.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <set>
#include <string>

namespace relmc {
namespace {

TEST(models, registry_names_are_unique_and_round_trip)
{
    std::set<std::string_view> names;
    for (const model_id m : model_registry()) {
        EXPECT_TRUE(names.insert(m->name).second) << m->name;
        EXPECT_EQ(model_from_name(m->name), m);
        EXPECT_FALSE(m->source.empty()) << m->name;
        EXPECT_FALSE(m->validity.empty()) << m->name;
        EXPECT_NE(m->kernel, nullptr) << m->name;
        for (const chief_transform* x : m->chief_inputs) EXPECT_NE(x->kernel, nullptr) << m->name;
        for (const model_option& o : m->options) {
            EXPECT_LE(o.min, o.default_value) << m->name << " " << o.name;
            EXPECT_LE(o.default_value, o.max) << m->name << " " << o.name;
        }
    }
    EXPECT_EQ(model_from_name("no_such_model"), std::nullopt);
    std::set<std::string_view> rules;
    for (const rule_id r : rule_registry()) {
        EXPECT_TRUE(rules.insert(r->name).second) << r->name;
        EXPECT_EQ(rule_from_name(r->name), r);
        EXPECT_NE(r->kernel, nullptr) << r->name;
    }
    EXPECT_EQ(rule_from_name("given"), &given_init);
    EXPECT_EQ(model_names().substr(0, 4), "cw, ");
}

// A test transform (not a model of the registry): the chief elements with a doubled and e replaced by 0.25.
void doubled_a(const constants& /*c*/, soa_cview osc, soa_view out) noexcept
{
    for (std::size_t i = 0; i < osc.n; ++i) {
        for (std::size_t j = 0; j < 6; ++j) out.at(j, i) = osc.at(j, i);
        out.at(0, i) = 2.0 * osc.at(0, i);
        out.at(1, i) = 0.25;
    }
}
constexpr chief_transform doubled_a_transform{"doubled_a", "test transform", doubled_a};
constexpr const chief_transform* probe_inputs[] = {&doubled_a_transform, &doubled_a_transform};
constexpr model_option probe_options[] = {{"gain", "-", "test option", 3.0, 0.0, 10.0, false},
                                          {"offset", "m", "test option", -1.0, -5.0, 5.0, false},
                                          {"order", "-", "test option", 2.0, 1.0, 4.0, true},
                                          {"use_map", "-", "test option", 1.0, 0.0, 1.0, true}};

// A probe model that writes what it was handed: (chief input 0's a, chief input 1's e, option 0, option 1, t, rel x).
void probe_kernel(const model_batch& in, std::span<const double> t, std::span<double> out)
{
    const std::size_t n = in.rel0.n;
    for (std::size_t k = 0; k < t.size(); ++k)
        for (std::size_t i = 0; i < n; ++i) {
            const double v[6] = {in.chief_inputs[0].at(0, i),
                                 in.chief_inputs[1].at(1, i),
                                 in.options[0],
                                 in.options[1] + 10.0 * in.options[2] + 100.0 * in.options[3],
                                 t[k],
                                 in.rel0.at(0, i)};
            for (std::size_t j = 0; j < 6; ++j) out[(6 * k + j) * n + i] = v[j];
        }
}
constexpr model_entry probe_model{"probe", "test", "test", probe_inputs, probe_options, probe_kernel};

TEST(models, chief_inputs_and_options_reach_the_kernel)
{
    const std::size_t n = 3;
    std::vector<double> chief(6 * n), rel(6 * n), out(6 * n * 2);
    for (std::size_t i = 0; i < n; ++i) {
        set_lane_elements({chief, n}, i, {7.0e6 + static_cast<double>(i), 0.01, 1.0, 0.0, 0.0, 0.0});
        set_lane6({rel, n}, i, state6::Constant(10.0 * static_cast<double>(i)));
    }
    const std::vector<double> t = {5.0, 7.0};
    predict_batch_times(probe_model, egm2008, {chief, n}, {rel, n}, t, out); // options defaulted
    for (std::size_t k = 0; k < 2; ++k)
        for (std::size_t i = 0; i < n; ++i) {
            EXPECT_EQ(out[(6 * k + 0) * n + i], 2.0 * (7.0e6 + static_cast<double>(i)));
            EXPECT_EQ(out[(6 * k + 1) * n + i], 0.25);
            EXPECT_EQ(out[(6 * k + 2) * n + i], 3.0);
            EXPECT_EQ(out[(6 * k + 3) * n + i], -1.0 + 20.0 + 100.0);
            EXPECT_EQ(out[(6 * k + 4) * n + i], t[k]);
            EXPECT_EQ(out[(6 * k + 5) * n + i], 10.0 * static_cast<double>(i));
        }
    const std::vector<double> opts = {4.5, 2.0, 3.0, 0.0};
    const state6 s = predict(probe_model, egm2008, {7.0e6, 0.0, 0.0, 0.0, 0.0, 0.0}, state6::Zero(), 9.0, opts);
    EXPECT_EQ(s[0], 1.4e7);
    EXPECT_EQ(s[2], 4.5);
    EXPECT_EQ(s[3], 2.0 + 30.0);
    EXPECT_EQ(s[4], 9.0);
    EXPECT_EQ(default_options(probe_model), (std::vector<double>{3.0, -1.0, 2.0, 1.0}));
}

// The option helpers the study parser and --option use: lookup by name, domain and whole-number checks, switches.
TEST(models, option_lookup_and_domains)
{
    EXPECT_EQ(option_index(probe_model, "offset"), std::optional<std::size_t>(1));
    EXPECT_EQ(option_index(probe_model, "gains"), std::nullopt);
    EXPECT_EQ(option_names(probe_model), "gain, offset, order, use_map");
    EXPECT_EQ(option_names(cw_model), "none");
    const model_option& gain = probe_model.options[0];
    const model_option& order = probe_model.options[2];
    EXPECT_TRUE(option_allows(gain, 0.0));
    EXPECT_TRUE(option_allows(gain, 2.5));
    EXPECT_TRUE(option_allows(gain, 10.0));
    EXPECT_FALSE(option_allows(gain, -1e-12));
    EXPECT_FALSE(option_allows(gain, 10.000001));
    EXPECT_FALSE(option_allows(gain, std::nan("")));
    EXPECT_TRUE(option_allows(order, 3.0));
    EXPECT_FALSE(option_allows(order, 2.5));
    EXPECT_FALSE(gain.is_switch());
    EXPECT_FALSE(order.is_switch());
    EXPECT_TRUE(probe_model.options[3].is_switch());
}

// Every registered option is usable: a unique name, a range, a default inside it.
TEST(models, registered_options_are_well_formed)
{
    for (const model_id m : model_registry())
        for (std::size_t q = 0; q < m->options.size(); ++q) {
            const model_option& o = m->options[q];
            EXPECT_FALSE(o.name.empty()) << m->name;
            EXPECT_EQ(option_index(*m, o.name), std::optional<std::size_t>(q)) << m->name << " " << o.name;
            EXPECT_LT(o.min, o.max) << m->name << " " << o.name;
            EXPECT_TRUE(option_allows(o, o.default_value)) << m->name << " " << o.name;
            EXPECT_FALSE(o.meaning.empty()) << m->name << " " << o.name;
        }
}

// predict_batch at one time writes the 6 x n layout, also in place over rel0 (a registered model).
TEST(models, single_time_batch_in_place)
{
    const std::size_t n = 5;
    std::vector<double> chief(6 * n), rel(6 * n), out(6 * n);
    for (std::size_t i = 0; i < n; ++i) {
        set_lane_elements({chief, n}, i, {7.0e6 + 1.0e4 * static_cast<double>(i), 0.0, 1.0, 0.0, 0.0, 0.0});
        set_lane6({rel, n}, i, state6::Constant(1.0 + static_cast<double>(i)));
    }
    predict_batch(cw_model, egm2008, {chief, n}, {rel, n}, 600.0, {out, n});
    for (std::size_t i = 0; i < n; ++i) {
        const state6 want = predict(cw_model, egm2008, lane_elements({chief, n}, i), lane6({rel, n}, i), 600.0);
        for (std::size_t j = 0; j < 6; ++j) EXPECT_EQ(out[j * n + i], want[static_cast<Eigen::Index>(j)]);
    }
    predict_batch(cw_model, egm2008, {chief, n}, {rel, n}, 600.0, {rel, n});
    EXPECT_EQ(rel, out);
}

} // namespace
} // namespace relmc
