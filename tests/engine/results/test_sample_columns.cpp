// The /samples table and the study's parameter catalogue name the same quantities twice: the catalogue
// (param_rows, engine/include/relmc/engine/study/parameter.hpp) declares each study key, the table
// (RELMC_SAMPLE_INPUT_COLUMNS, result_columns.hpp) the column that records its drawn value, named as the key so that a
// reader finds a_m or i_deg under the name the study used (docs/hdf5-schema.md). This test keeps the two in step: a
// parameter added to the catalogue without its column, a column renamed, or one in units other than the study key's
// fails here.
#include "relmc/engine/results/result_columns.hpp"
#include "relmc/engine/study/parameter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace {

using namespace relmc;

// The units a column named as a study key holds: the key's own (degrees for _deg keys), else the SI unit, with the
// file's "1" for dimensionless.
std::string key_units(const param_info& p)
{
    if (p.key.ends_with("_deg")) return "deg";
    return p.unit == "-" ? std::string("1") : std::string(p.unit);
}

// The column of a study key: named as the key, or key_<section> for a key that [chief] and [deputy] both have (the
// spacecraft coefficients cd_area_over_mass, cr_area_over_mass).
std::string column_name(const param_info& p)
{
    const auto cat = param_catalogue();
    const auto shared = std::count_if(cat.begin(), cat.end(), [&](const param_info& q) { return q.key == p.key; });
    return shared > 1 ? std::string(p.key) + "_" + std::string(p.section) : std::string(p.key);
}

TEST(sample_columns, every_study_parameter_has_its_column_in_its_units)
{
    const auto cols = columns_of<sample_input_row>();
    std::size_t checked = 0;
    for (const param_info& p : param_catalogue()) {
        const column_def* found = nullptr;
        const std::string name = column_name(p);
        for (const column_def& c : cols)
            if (std::string_view(c.name) == name) found = &c;
        ASSERT_NE(found, nullptr) << "study key " << p.section << "." << p.key << " has no /samples column " << name;
        EXPECT_EQ(std::string(found->units), key_units(p)) << "column " << name;
        EXPECT_EQ(found->type, column_def::kind::f64) << "column " << name;
        ++checked;
    }
    EXPECT_EQ(checked, param_catalogue().size());
    EXPECT_GE(checked, 14U); // a, hp, e, i, raan, argp, f, x, y, z, vx, vy, vz, rho: the catalogue is not empty
}

// One unit per quantity across the tables (result_columns.hpp, docs/hdf5-schema.md): a column name, with the control
// table's final_ prefix taken off (final_d_raan_rate is d_raan_rate over the last segment), has the same units in
// every table it appears in. The truth table's drift rates are per revolution of the chief (Hou eq. 35); the control
// tables once stored the same rates in rad/s, which this test refused.
TEST(sample_columns, a_quantity_has_one_unit_in_every_table)
{
    struct seen {
        std::string units, table;
    };
    std::vector<std::pair<std::string, seen>> first;
    std::size_t shared = 0;
    auto check = [&](const char* table, std::span<const column_def> cols) {
        for (const column_def& c : cols) {
            std::string name(c.name);
            if (name.starts_with("final_")) name.erase(0, 6);
            const auto it = std::find_if(first.begin(), first.end(), [&](const auto& q) { return q.first == name; });
            if (it == first.end()) {
                first.push_back({name, {c.units, table}});
                continue;
            }
            ++shared;
            EXPECT_EQ(std::string(c.units), it->second.units)
                << "column " << c.name << " of " << table << " against " << name << " of " << it->second.table;
        }
    };
    check("/samples", columns_of<sample_input_row>());
    check("truth/samples", columns_of<truth_sample_row>());
    check("<model>/samples", columns_of<model_sample_row>());
    check("/control/<rule>/samples", columns_of<control_sample_row>());
    check("/control/<rule>/maneuvers", columns_of<control_maneuver_row>());
    // sample_index and status in every table, the three drift rates in truth, control samples and maneuvers.
    EXPECT_GE(shared, 4U + 3U + 6U);
}

} // namespace
