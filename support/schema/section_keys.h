#pragma once
// Each section of a case file declares its keys in one function, grouped in files by module
// (run_keys.cc, fem_keys.cc, dem_keys.cc, liquid_keys.cc, coupling_keys.cc, output_keys.cc).
// case_schema.cc calls them in the order of `mushy keys` and the docs.
#include <vector>

#include "support/case_schema.h"

namespace mushy::schema {

void declare_run_keys(std::vector<KeySpec>& k);
void declare_geometry_keys(std::vector<KeySpec>& k);
void declare_stroke_keys(std::vector<KeySpec>& k);
void declare_fem_keys(std::vector<KeySpec>& k);
void declare_dem_keys(std::vector<KeySpec>& k);
void declare_grains_keys(std::vector<KeySpec>& k);
void declare_contact_keys(std::vector<KeySpec>& k);
void declare_liquid_keys(std::vector<KeySpec>& k);
void declare_time_keys(std::vector<KeySpec>& k);
void declare_packing_keys(std::vector<KeySpec>& k);
void declare_metrics_keys(std::vector<KeySpec>& k);
void declare_output_keys(std::vector<KeySpec>& k);
void declare_coupling_keys(std::vector<KeySpec>& k);
void declare_transport_keys(std::vector<KeySpec>& k);
// Marks the approximation knobs (knob_keys.cc), after every key is declared.
void mark_approximation_knobs(std::vector<KeySpec>& k);

}  // namespace mushy::schema
