// Dispatch from model and rule ids to the kernels. The engine never re-implements a formula: it calls these.
#include "relmc/kernels/models.hpp"

#include "relmc/kernels/circle_designs.hpp"
#include "relmc/kernels/cw.hpp"
#include "relmc/kernels/energy_match.hpp"
#include "relmc/kernels/gim_alfriend.hpp"
#include "relmc/kernels/j2_rules.hpp"
#include "relmc/kernels/koenig_j2.hpp"
#include "relmc/kernels/lawden_periodic.hpp"
#include "relmc/kernels/yamanaka_ankersen.hpp"
#include "relmc/kernels/zhang_exact.hpp"
#include "relmc/kernels/zhang_first_order.hpp"

#include <limits>

namespace relmc {

state6 predict(model_id id, const constants& c, const elements& chief0, const state6& rel0_H, double t)
{
    switch (id) {
    case model_id::cw:
        return cw_predict(c, chief0, rel0_H, t);
    case model_id::zhang_exact:
        return zhang_exact_predict(c, chief0, rel0_H, t);
    case model_id::zhang_first_order:
        return zhang_first_order_predict(c, chief0, rel0_H, t);
    case model_id::lawden_periodic:
        return lawden_periodic_predict(c, chief0, rel0_H, t);
    case model_id::yamanaka_ankersen:
        return yamanaka_ankersen_predict(c, chief0, rel0_H, t);
    case model_id::koenig_j2:
        return koenig_j2_predict(c, chief0, rel0_H, t);
    case model_id::gim_alfriend:
        return gim_alfriend_predict(c, chief0, rel0_H, t);
    }
    return state6::Constant(std::numeric_limits<double>::quiet_NaN());
}

void predict_batch(model_id id, const constants& c, soa_cview chief0, soa_cview rel0, double t, soa_view out)
{
    switch (id) {
    case model_id::cw:
        cw_predict_batch(c, chief0, rel0, t, out);
        return;
    case model_id::zhang_exact:
        zhang_exact_predict_batch(c, chief0, rel0, t, out);
        return;
    case model_id::zhang_first_order:
        zhang_first_order_predict_batch(c, chief0, rel0, t, out);
        return;
    case model_id::lawden_periodic:
        lawden_periodic_predict_batch(c, chief0, rel0, t, out);
        return;
    case model_id::yamanaka_ankersen:
        yamanaka_ankersen_predict_batch(c, chief0, rel0, t, out);
        return;
    case model_id::koenig_j2:
        koenig_j2_predict_batch(c, chief0, rel0, t, out);
        return;
    case model_id::gim_alfriend:
        gim_alfriend_predict_batch(c, chief0, rel0, t, out);
        return;
    }
}

void predict_batch_times(model_id id, const constants& c, soa_cview chief0, soa_cview rel0, std::span<const double> t,
                         std::span<double> out)
{
    switch (id) {
    case model_id::cw:
        cw_predict_batch_times(c, chief0, rel0, t, out);
        return;
    case model_id::zhang_exact:
        zhang_exact_predict_batch_times(c, chief0, rel0, t, out);
        return;
    case model_id::zhang_first_order:
        zhang_first_order_predict_batch_times(c, chief0, rel0, t, out);
        return;
    case model_id::lawden_periodic:
        lawden_periodic_predict_batch_times(c, chief0, rel0, t, out);
        return;
    case model_id::yamanaka_ankersen:
        yamanaka_ankersen_predict_batch_times(c, chief0, rel0, t, out);
        return;
    case model_id::koenig_j2:
        koenig_j2_predict_batch_times(c, chief0, rel0, t, out);
        return;
    case model_id::gim_alfriend:
        gim_alfriend_predict_batch_times(c, chief0, rel0, t, out);
        return;
    }
}

void predict_batch_reduce(model_id id, const constants& c, soa_cview chief0, soa_cview rel0, std::span<const double> t,
                          prediction_sink& sink, std::size_t k0)
{
    switch (id) {
    case model_id::cw:
        cw_predict_batch_reduce(c, chief0, rel0, t, sink, k0);
        return;
    case model_id::zhang_exact:
        zhang_exact_predict_batch_reduce(c, chief0, rel0, t, sink, k0);
        return;
    case model_id::zhang_first_order:
        zhang_first_order_predict_batch_reduce(c, chief0, rel0, t, sink, k0);
        return;
    case model_id::lawden_periodic:
        lawden_periodic_predict_batch_reduce(c, chief0, rel0, t, sink, k0);
        return;
    case model_id::yamanaka_ankersen:
        yamanaka_ankersen_predict_batch_reduce(c, chief0, rel0, t, sink, k0);
        return;
    case model_id::koenig_j2:
        koenig_j2_predict_batch_reduce(c, chief0, rel0, t, sink, k0);
        return;
    case model_id::gim_alfriend:
        gim_alfriend_predict_batch_reduce(c, chief0, rel0, t, sink, k0);
        return;
    }
}

state6 initialize(rule_id id, const constants& c, const elements& chief, const state6& rel_H, const rule_params& p)
{
    switch (id) {
    case rule_id::given:
        return rel_H;
    case rule_id::cw_no_drift:
        return cw_no_drift_rule(c, chief, rel_H, p);
    case rule_id::energy_match:
        return energy_match_rule(c, chief, rel_H, p);
    case rule_id::zhang_circle:
        return zhang_circle_rule(c, chief, rel_H, p);
    case rule_id::hill_circle:
        return hill_circle_rule(c, chief, rel_H, p);
    case rule_id::lawden_periodic:
        return lawden_periodic_rule(c, chief, rel_H, p);
    case rule_id::j2_rule1:
        return j2_rule1_rule(c, chief, rel_H, p);
    case rule_id::j2_rule1_nl:
        return j2_rule1_nl_rule(c, chief, rel_H, p);
    case rule_id::j2_rule2:
        return j2_rule2_rule(c, chief, rel_H, p);
    case rule_id::j2_rule2_nl:
        return j2_rule2_nl_rule(c, chief, rel_H, p);
    }
    return rel_H;
}

void initialize_batch(rule_id id, const constants& c, soa_cview chief, soa_view rel, std::span<const double> rho_m)
{
    switch (id) {
    case rule_id::given:
        return;
    case rule_id::cw_no_drift:
        cw_no_drift_rule_batch(c, chief, rel, rho_m);
        return;
    case rule_id::energy_match:
        energy_match_rule_batch(c, chief, rel, rho_m);
        return;
    case rule_id::zhang_circle:
        zhang_circle_rule_batch(c, chief, rel, rho_m);
        return;
    case rule_id::hill_circle:
        hill_circle_rule_batch(c, chief, rel, rho_m);
        return;
    case rule_id::lawden_periodic:
        lawden_periodic_rule_batch(c, chief, rel, rho_m);
        return;
    case rule_id::j2_rule1:
        j2_rule1_rule_batch(c, chief, rel, rho_m);
        return;
    case rule_id::j2_rule1_nl:
        j2_rule1_nl_rule_batch(c, chief, rel, rho_m);
        return;
    case rule_id::j2_rule2:
        j2_rule2_rule_batch(c, chief, rel, rho_m);
        return;
    case rule_id::j2_rule2_nl:
        j2_rule2_nl_rule_batch(c, chief, rel, rho_m);
        return;
    }
}

} // namespace relmc
