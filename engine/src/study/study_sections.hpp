// The sections of a study file parsed outside study.cpp (docs/studies.md): the sampled parameters of [chief] and
// [deputy] (study_parameters.cpp), [models] and [truth] (study_models_truth.cpp). Each checks its keys and writes
// them into st, or throws study_error through p.
#pragma once

#include "study/toml_fields.hpp"

namespace relmc {

void parse_chief_section(const parser& p, const section& sec, study& st);
void parse_deputy_section(const parser& p, const section& sec, study& st);
void parse_models_section(const parser& p, const section& sec, study& st);
void parse_truth_section(const parser& p, const section& sec, study& st);

} // namespace relmc
