// Tests of the study-file parser: valid files parse to the expected SI values, every invalid file is rejected with
// its one exact message (file:line:col: key: reason), and every study shipped in studies/ validates.
#include "relmc/engine/evaluate/trajectory_selection.hpp"
#include "relmc/engine/study/study.hpp"
#include "relmc/engine/study/truth_forces.hpp"
#include "relmc/kernels/forces/force_registry.hpp"
#include "relmc/kernels/models/cw.hpp"
#include "relmc/kernels/models/gim_alfriend.hpp"
#include "relmc/kernels/models/koenig_j2.hpp"
#include "relmc/kernels/models/yamanaka_ankersen.hpp"
#include "relmc/kernels/rules/circle_designs.hpp"
#include "relmc/kernels/rules/j2_rules.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using namespace relmc;

namespace {

std::string read_text(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

const fs::path data_dir = fs::path(RELMC_SOURCE_DIR) / "tests" / "data" / "studies";

// A complete study using every section and most keys.
constexpr std::string_view full_study = R"(# full example
[study]
name = "full-1"
description = "every section"
seed = 42
samples = 3

[sampling]
method = "sobol"
scramble = false

[constants]
preset = "hou2012"
j2 = 1.0e-3

[chief]
a_m = [7.0e6, 8.0e6]
e = {grid = "linear", from = 0.0, to = 0.05, count = 3}
i_deg = 90
raan_deg = {dist = "uniform", min = -10.0, max = 10.0}
argp_deg = 30.0
f_deg = {dist = "normal", mean = 45.0, sd = 2.0}

[deputy]
velocity = "inertial"
x_m = 100
y_m = -200.5
z_m = {dist = "normal", mean = 0.0, sd = 50.0, min = -100.0, max = 100.0}
vz_mps = 0.25
rho_m = {grid = "log", from = 10.0, to = 1.0e5, count = 5}

[initializations]
rules = ["j2_rule1", "zhang_circle", "given"]

[models]
list = ["yamanaka_ankersen", "cw"]

[truth]
forces = ["two_body", "moon_circular"]
accuracy = 1e-10
integrator = "cvode"
rtol = 1e-11
atol_m = 1e-7
moon_inclination_deg = 5.0
moon_phase_deg = 90.0

[time]
t_s = [0.0, 60.0, 120.5]

[output]
path = "out/full.h5"
trajectories = 2
)";

// The smallest valid study: every optional section and key left to its default.
constexpr std::string_view minimal_study = R"([study]
name = "t"
seed = 1

[chief]
a_m = 7.0e6

[initializations]
rules = ["given"]

[models]
list = ["cw"]

[time]
orbits = 2
)";

} // namespace

TEST(study, full_example_parses_to_si_values)
{
    const study st = parse_study_text(full_study, "inline/full.toml");
    EXPECT_EQ(st.file, "inline/full.toml");
    EXPECT_EQ(st.text, full_study); // kept verbatim for the result file
    EXPECT_EQ(st.name, "full-1");
    EXPECT_EQ(st.description, "every section");
    EXPECT_EQ(st.seed, 42U);
    EXPECT_EQ(st.samples, 3U);
    EXPECT_EQ(st.method, sampling_method::sobol);
    EXPECT_FALSE(st.scramble);

    // hou2012 preset (constants.hpp) with J2 overridden.
    EXPECT_EQ(st.constants_preset, "hou2012");
    EXPECT_EQ(st.consts.mu, hou2012.mu);
    EXPECT_EQ(st.consts.r_e, hou2012.r_e);
    EXPECT_EQ(st.consts.j2, 1.0e-3);

    // Unit conversion is one multiplication by pi/180 for _deg keys: compare to the same product, exactly.
    const auto& a = st.param(param_id::a);
    EXPECT_EQ(a.kind, param_kind::list);
    EXPECT_EQ(a.values, (std::vector<double>{7.0e6, 8.0e6}));
    const auto& e = st.param(param_id::e);
    EXPECT_EQ(e.kind, param_kind::grid);
    ASSERT_EQ(e.values.size(), 3U);
    EXPECT_EQ(e.values[0], 0.0);
    EXPECT_DOUBLE_EQ(e.values[1], 0.025);
    EXPECT_EQ(e.values[2], 0.05);
    EXPECT_EQ(st.param(param_id::i).values.front(), 90.0 * deg);
    const auto& raan = st.param(param_id::raan);
    EXPECT_EQ(raan.kind, param_kind::uniform);
    EXPECT_EQ(raan.lo, -10.0 * deg);
    EXPECT_EQ(raan.hi, 10.0 * deg);
    EXPECT_EQ(st.param(param_id::argp).values.front(), 30.0 * deg);
    const auto& f = st.param(param_id::f);
    EXPECT_EQ(f.kind, param_kind::normal);
    EXPECT_EQ(f.mean, 45.0 * deg);
    EXPECT_EQ(f.sd, 2.0 * deg);
    EXPECT_TRUE(std::isinf(f.lo) && f.lo < 0);
    EXPECT_TRUE(std::isinf(f.hi) && f.hi > 0);
    EXPECT_FALSE(st.param(param_id::hp).present);
    EXPECT_FALSE(st.chief_by_perigee_altitude);

    EXPECT_EQ(st.deputy_velocity, velocity_frame::inertial);
    EXPECT_EQ(st.param(param_id::x).values.front(), 100.0);
    EXPECT_EQ(st.param(param_id::y).values.front(), -200.5);
    const auto& z = st.param(param_id::z);
    EXPECT_EQ(z.kind, param_kind::normal);
    EXPECT_EQ(z.lo, -100.0);
    EXPECT_EQ(z.hi, 100.0);
    EXPECT_FALSE(st.param(param_id::vx).present);
    EXPECT_FALSE(st.param(param_id::vy).present);
    EXPECT_EQ(st.param(param_id::vz).values.front(), 0.25);
    // Log grid 10 .. 1e5 in 5 values: exact decades (10^k is exact in binary64 for these k).
    EXPECT_EQ(st.param(param_id::rho).values, (std::vector<double>{10.0, 100.0, 1000.0, 1.0e4, 1.0e5}));

    EXPECT_EQ(st.rules, (std::vector<rule_id>{&j2_rule1_init, &zhang_circle_init, &given_init}));
    EXPECT_EQ(st.models, (std::vector<model_id>{&yamanaka_ankersen_model, &cw_model}));

    EXPECT_TRUE(st.truth.forces.two_body);
    EXPECT_FALSE(st.truth.forces.j2);
    EXPECT_TRUE(st.truth.forces.moon_circular);
    EXPECT_EQ(st.truth.accuracy, 1e-10);
    EXPECT_EQ(st.truth.integrator, truth_integrator::cvode);
    EXPECT_EQ(st.truth.rtol, 1e-11);
    EXPECT_EQ(st.truth.atol_m, 1e-7);
    EXPECT_EQ(st.truth.forces.moon_params.inclination, 5.0 * deg);
    EXPECT_EQ(st.truth.forces.moon_params.phase, 90.0 * deg);
    EXPECT_EQ(st.truth.forces.moon_params.mu, 4.9028e12); // Hou section 4, untouched

    EXPECT_TRUE(st.time.explicit_times);
    EXPECT_EQ(st.time.t_s, (std::vector<double>{0.0, 60.0, 120.5}));
    EXPECT_EQ(st.output.path, "out/full.h5");
    EXPECT_EQ(st.output.per_sweep_point, 2U);
    EXPECT_EQ(st.output.trajectories_of, trajectory_choice::valid);
    // Two draws a sweep point valid at t = 0 under every rule: none, since j2_rule1 is invalid at e = 0 (it divides
    // by e) and unbound at every other draw of this study (j2 = 1e-3; a run of it gives invalid_input 30, unbound 60).
    EXPECT_TRUE(with_trajectory_selection(st).output.trajectory_samples().empty());

    // Sweep: a (2) x e (3) x rho (5) = 30 points in canonical order; raan, f, z distributed.
    EXPECT_EQ(st.swept, (std::vector<param_id>{param_id::a, param_id::e, param_id::rho}));
    EXPECT_EQ(st.random, (std::vector<param_id>{param_id::raan, param_id::f, param_id::z}));
    EXPECT_EQ(st.sweep_points, 30U);
    EXPECT_EQ(st.total_samples, 90U);
}

// The force parameters ([truth] keys of their own, truth_forces.hpp): each row's default is the value of a default
// force_model, each force is a registered one, and each row sets its own member (the rows set distinct values and
// each reads back its own).
TEST(study, force_parameters_default_to_the_force_model_and_set_their_own_member)
{
    force_model fm;
    for (const force_parameter& q : force_parameters) {
        EXPECT_EQ(q.in(fm), q.default_value * q.to_si) << q.key;
        EXPECT_TRUE(force_from_name(q.force).has_value()) << q.key;
        EXPECT_TRUE(q.domain.contains(q.default_value)) << q.key;
    }
    for (std::size_t k = 0; k < force_parameters.size(); ++k) force_parameters[k].in(fm) = 1.0 + double(k);
    for (std::size_t k = 0; k < force_parameters.size(); ++k)
        EXPECT_EQ(force_parameters[k].in(fm), 1.0 + double(k)) << force_parameters[k].key;
}

TEST(study, minimal_example_takes_the_documented_defaults)
{
    const study st = parse_study_text(minimal_study, "inline/minimal.toml");
    EXPECT_EQ(st.samples, 1U);
    EXPECT_EQ(st.method, sampling_method::random);
    EXPECT_TRUE(st.scramble);
    EXPECT_EQ(st.constants_preset, "egm2008");
    EXPECT_EQ(st.consts.mu, egm2008.mu);
    EXPECT_EQ(st.consts.j2, egm2008.j2);
    EXPECT_EQ(st.param(param_id::e).present, false);
    EXPECT_EQ(st.deputy_velocity, velocity_frame::rotating);
    // Without [truth] forces: the default forces, relmc propagate's without --forces (force_registry.hpp), two-body.
    EXPECT_EQ(enabled_force_names(st.truth.forces, ","), "two_body");
    // No rtol / atol_m: the integrator's tolerances are derived from the default accuracy (truth.hpp).
    EXPECT_EQ(st.truth.accuracy, 1e-9);
    EXPECT_EQ(st.truth.integrator, truth_integrator::rkn86);
    EXPECT_EQ(st.truth.rtol, 0.0);
    EXPECT_EQ(st.truth.atol_m, 0.0);
    EXPECT_FALSE(st.time.explicit_times);
    EXPECT_EQ(st.time.orbits, 2U);
    EXPECT_EQ(st.time.points_per_orbit, 64U);
    EXPECT_EQ(st.output.path, "t.h5");
    EXPECT_EQ(st.output.per_sweep_point, 0U);
    EXPECT_TRUE(st.swept.empty());
    EXPECT_TRUE(st.random.empty());
    EXPECT_EQ(st.total_samples, 1U);
}

TEST(study, perigee_altitude_alternative_and_grid_endpoints)
{
    // hp_m with e up to 0.8: a = (R_E + hp) / (1 - e) is always above the surface, so this is valid although
    // a fixed a_m with the same e would not be.
    std::string text(minimal_study);
    text.replace(text.find("a_m = 7.0e6"), 11,
                 "hp_m = 400e3\ne = {grid = \"linear\", from = 0.0, to = 0.8, count = 9}");
    const study st = parse_study_text(text, "inline/hp.toml");
    EXPECT_TRUE(st.chief_by_perigee_altitude);
    EXPECT_EQ(st.param(param_id::hp).values.front(), 400e3);
    const auto& e = st.param(param_id::e).values;
    ASSERT_EQ(e.size(), 9U);
    // Linear grid: from + (to - from) j / (count - 1), then the nearest double of its 12-digit decimal: the double
    // of the decimal j / 10 exactly (the literal's value, as a user's df[df.e == 0.3] compares with), where the
    // unrounded 0.8 * 3 / 8 is 0.30000000000000004.
    const double decimals[] = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8};
    for (std::size_t j = 0; j < e.size(); ++j) EXPECT_EQ(e[j], decimals[j]) << j;
    EXPECT_EQ(e.back(), 0.8); // the endpoint is exactly the written value
}

TEST(study, an_error_carries_file_line_column_and_key)
{
    std::string text(minimal_study);
    text.replace(text.find("a_m = 7.0e6"), 11, "a_m = 7.0e6\ne = 1.2");
    try {
        (void)parse_study_text(text, "studies/x.toml");
        FAIL() << "no exception";
    } catch (const study_error& err) {
        EXPECT_STREQ(err.what(), "studies/x.toml:7:1: [chief] e = 1.2: eccentricity must be in [0, 1)");
        EXPECT_EQ(err.file(), "studies/x.toml");
        EXPECT_EQ(err.line(), 7);
        EXPECT_EQ(err.column(), 1);
        EXPECT_EQ(err.key(), "[chief] e = 1.2");
        EXPECT_EQ(err.reason(), "eccentricity must be in [0, 1)");
    }
}

TEST(study, unreadable_file_is_a_study_error)
{
    const fs::path p = data_dir / "does_not_exist.toml";
    try {
        (void)parse_study_file(p);
        FAIL() << "no exception";
    } catch (const study_error& err) {
        EXPECT_EQ(std::string(err.what()), p.string() + ": cannot read the study file (No such file or directory)");
    }
}

TEST(study, file_errors_name_the_path_given)
{
    const fs::path p = data_dir / "invalid" / "eccentricity_too_large.toml";
    try {
        (void)parse_study_file(p);
        FAIL() << "no exception";
    } catch (const study_error& err) {
        EXPECT_EQ(std::string(err.what()), p.string() + ":8:1: [chief] e = 1.2: eccentricity must be in [0, 1)");
    }
}

// Each file in tests/data/studies/invalid/ starts with "# expect: <message>", the exact what() of the error it
// must raise when parsed under the pseudo-path "invalid/<file name>"; {models}, {rules} and {forces} in it stand for
// the registries' names (model_names(), rule_names(), force_names()), so that a new model or force does not edit the
// corpus.
TEST(study, every_invalid_file_gets_its_exact_message)
{
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(data_dir / "invalid"))
        if (entry.path().extension() == ".toml") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    ASSERT_GE(files.size(), 30U);
    for (const auto& p : files) {
        const std::string text = read_text(p);
        const std::string tag = "# expect: ";
        ASSERT_EQ(text.rfind(tag, 0), 0U) << p;
        std::string expected = text.substr(tag.size(), text.find('\n') - tag.size());
        for (const auto& [key, names] :
             {std::pair{std::string("{models}"), model_names()}, std::pair{std::string("{rules}"), rule_names()},
              std::pair{std::string("{forces}"), force_names()}})
            if (const auto at = expected.find(key); at != std::string::npos) expected.replace(at, key.size(), names);
        const std::string pseudo = "invalid/" + p.filename().string();
        try {
            (void)parse_study_text(text, pseudo);
            ADD_FAILURE() << p << " parsed without error";
        } catch (const study_error& err) {
            EXPECT_EQ(std::string(err.what()), expected) << p;
            EXPECT_EQ(err.file(), pseudo);
        }
    }
}

// Model options (docs/studies.md [models]): a sub-table sets some, the rest and the other models keep the defaults,
// in declaration order; a switch may be written as a boolean.
TEST(study, model_options_from_a_sub_table)
{
    const study st = parse_study_file(data_dir / "valid" / "model_options.toml");
    ASSERT_EQ(st.models, (std::vector<model_id>{&cw_model, &koenig_j2_model, &gim_alfriend_model}));
    ASSERT_EQ(st.model_options.size(), 3U);
    EXPECT_TRUE(st.model_options[0].empty());
    EXPECT_EQ(st.model_options[1], std::vector<double>{0.0});
    EXPECT_TRUE(st.model_options[2].empty());
    EXPECT_EQ(st.options_of(1).size(), 1U);
    const study dflt =
        parse_study_text("[study]\nname = \"t\"\nseed = 1\n[chief]\na_m = 7e6\n[initializations]\nrules = [\"given\"]\n"
                         "[models]\nlist = [\"koenig_j2\"]\n[time]\norbits = 1\n",
                         "inline");
    EXPECT_EQ(dflt.model_options.at(0), default_options(koenig_j2_model));
    const study one =
        parse_study_text("[study]\nname = \"t\"\nseed = 1\n[chief]\na_m = 7e6\n[initializations]\nrules = [\"given\"]\n"
                         "[models]\nlist = [\"koenig_j2\"]\nkoenig_j2 = {mean_map = 0}\n[time]\norbits = 1\n",
                         "inline");
    EXPECT_EQ(one.model_options.at(0), std::vector<double>{0.0});
}

TEST(study, every_valid_test_file_parses)
{
    int n = 0;
    for (const auto& entry : fs::directory_iterator(data_dir / "valid")) {
        if (entry.path().extension() != ".toml") continue;
        ++n;
        EXPECT_NO_THROW((void)parse_study_file(entry.path())) << entry.path();
    }
    EXPECT_GE(n, 1);
}

// Every study shipped in studies/ validates, and its name is its file name (the CLI and scripts rely on it).
TEST(study, every_shipped_study_parses)
{
    int n = 0;
    for (const auto& entry : fs::directory_iterator(fs::path(RELMC_SOURCE_DIR) / "studies")) {
        if (entry.path().extension() != ".toml") continue;
        ++n;
        try {
            const study st = parse_study_file(entry.path());
            EXPECT_EQ(st.name, entry.path().stem().string());
            EXPECT_GE(st.total_samples, 1U);
        } catch (const study_error& err) {
            ADD_FAILURE() << err.what();
        }
    }
    EXPECT_GE(n, 5);
}

TEST(study, shipped_studies_hold_the_paper_cases)
{
    const fs::path dir = fs::path(RELMC_SOURCE_DIR) / "studies";
    // Hou et al. 2012 section 3 (text after eq. (28)).
    const study hou = parse_study_file(dir / "hou2012_rules.toml");
    EXPECT_EQ(hou.consts.j2, 1.0820e-3);
    EXPECT_EQ(hou.param(param_id::a).values.front(), 1.3156e7);
    EXPECT_EQ(hou.param(param_id::e).values.front(), 0.5);
    EXPECT_EQ(hou.param(param_id::i).values.front(), 45.0 * deg);
    EXPECT_EQ(hou.param(param_id::argp).values.front(), 30.0 * deg);
    EXPECT_EQ(hou.param(param_id::f).values.front(), 30.0 * deg);
    EXPECT_EQ(hou.param(param_id::x).values.front(), 344.2817);
    EXPECT_EQ(hou.param(param_id::z).values.front(), 68.8564);
    EXPECT_EQ(hou.param(param_id::vz).values.front(), 0.1070);
    EXPECT_EQ(hou.deputy_velocity, velocity_frame::inertial);
    EXPECT_EQ(hou.time.orbits, 50U);
    EXPECT_TRUE(hou.truth.forces.j2);
    EXPECT_EQ(hou.rules.size(), 5U);

    // Zhang et al. 2002 Example 1 / Fig. 3.
    const study zh = parse_study_file(dir / "zhang2002_fig3.toml");
    EXPECT_EQ(zh.consts.mu, 3.986e14);
    EXPECT_EQ(zh.param(param_id::a).values.front(), 7500.0e3);
    EXPECT_EQ(zh.param(param_id::rho).values, (std::vector<double>{10.0e3, 150.0e3, 1000.0e3}));
    EXPECT_EQ(zh.rules, (std::vector<rule_id>{&zhang_circle_init, &hill_circle_init}));
    EXPECT_FALSE(zh.truth.forces.j2);
    EXPECT_EQ(zh.total_samples, 3U);

    // The default study runs the ten rules and the six models of its README table (the five J2-free ones and
    // koenig_j2); models registered later do not enter it (its results stay bit-identical as the registry grows).
    const study def = parse_study_file(dir / "default.toml");
    EXPECT_EQ(def.rules.size(), 10U);
    EXPECT_EQ(def.models.size(), 6U);
    EXPECT_EQ(def.models.back(), &koenig_j2_model);
    EXPECT_GE(def.total_samples, 1000U);
    // The J2 model assessment runs every registered model (list = "all") but the drag models, which read per-lane
    // drag inputs (under its J2 truth their derivatives from the density model are zero: they are koenig_j2); the
    // LEO drag assessment runs every registered model. Both in the registry's order.
    const study j2a = parse_study_file(dir / "j2_model_assessment.toml");
    std::vector<model_id> without_inputs;
    for (const model_id m : model_registry())
        if (m->needs.empty()) without_inputs.push_back(m);
    EXPECT_EQ(j2a.models, without_inputs);
    const study drag = parse_study_file(dir / "leo_drag_assessment.toml");
    const auto registry = model_registry();
    EXPECT_EQ(drag.models, std::vector<model_id>(registry.begin(), registry.end()));
    EXPECT_TRUE(drag.truth.forces.drag);
}

// Hou et al. 2012 sec. 4 (text after Fig. 9): the control studies hold the paper's case and the [control] table.
TEST(study, shipped_control_studies_hold_the_hou_section4_case)
{
    const fs::path dir = fs::path(RELMC_SOURCE_DIR) / "studies";
    for (const char* name : {"hou2012_control", "hou2012_control_free", "hou2012_control_moon",
                             "hou2012_control_moon_free", "hou2012_control_mc"}) {
        const study st = parse_study_file(dir / (std::string(name) + ".toml"));
        SCOPED_TRACE(name);
        EXPECT_EQ(st.consts.j2, 1.0820e-3);
        EXPECT_EQ(st.param(param_id::a).values.front(), 1.3156e7);
        EXPECT_EQ(st.param(param_id::e).values.front(), 0.5);
        EXPECT_EQ(st.param(param_id::i).values.front(), 88.0 * deg);
        EXPECT_EQ(st.param(param_id::raan).values.front(), 0.0);
        EXPECT_EQ(st.param(param_id::argp).values.front(), 30.0 * deg);
        EXPECT_EQ(st.param(param_id::f).values.front(), 30.0 * deg);
        EXPECT_EQ(st.rules, (std::vector<rule_id>{&j2_rule2_nl_init}));
        EXPECT_EQ(st.deputy_velocity, velocity_frame::inertial);
        EXPECT_TRUE(st.truth.forces.j2);
        EXPECT_EQ(st.time.orbits, 5000U);
        ASSERT_TRUE(st.control.enabled);
        EXPECT_EQ(st.control.every_revs, 1000U);
        EXPECT_FALSE(st.control.f_given); // the control point is the chief's initial f = 30 deg
        EXPECT_EQ(st.control.points_per_orbit % st.time.points_per_orbit, 0U);
        const std::string n(name);
        EXPECT_EQ(st.control.apply, n.find("free") == std::string::npos);
        EXPECT_EQ(st.truth.forces.moon_circular, n.find("moon") != std::string::npos);
        if (n == "hou2012_control_mc") {
            EXPECT_EQ(st.param(param_id::x).kind, param_kind::uniform);
            EXPECT_DOUBLE_EQ(st.param(param_id::x).lo, 0.5 * 6378.1363);
            EXPECT_DOUBLE_EQ(st.param(param_id::x).hi, 1.5 * 6378.1363);
        } else {
            EXPECT_EQ(st.param(param_id::x).values.front(), 6378.1363);
            EXPECT_EQ(st.param(param_id::y).values.front(), 6378.1363);
            EXPECT_EQ(st.param(param_id::z).values.front(), 6378.1363);
        }
    }
    // A study without [control] has none.
    EXPECT_FALSE(parse_study_file(dir / "hou2012_rules.toml").control.enabled);
}

// The complete example of docs/studies.md parses, with the sample count the text states.
TEST(study, documented_example_parses)
{
    const std::string doc = read_text(fs::path(RELMC_SOURCE_DIR) / "docs" / "studies.md");
    const std::string open = "## A complete example";
    const auto at = doc.find(open);
    ASSERT_NE(at, std::string::npos);
    const auto begin = doc.find("```toml\n", at);
    ASSERT_NE(begin, std::string::npos);
    const auto end = doc.find("```", begin + 8);
    ASSERT_NE(end, std::string::npos);
    const study st = parse_study_text(doc.substr(begin + 8, end - begin - 8), "docs/studies.md");
    EXPECT_EQ(st.sweep_points, 10U);
    EXPECT_EQ(st.total_samples, 5120U);
    EXPECT_EQ(st.swept, (std::vector<param_id>{param_id::e, param_id::i}));
    EXPECT_EQ(st.rules.size(), 4U);
}
