// The approximation knobs: the keys that trade accuracy for speed (issue "Speed against
// accuracy"), in one table, with the way each is more accurate. `mushy keys` marks them and
// `mushy study` takes a knob's reference at its accurate end. Physical inputs (stiffness,
// viscosity, friction) are not knobs: they are the material, not an approximation of it.
#include <stdexcept>
#include <string_view>
#include <utility>

#include "support/schema/section_keys.h"

namespace mushy::schema {

void mark_approximation_knobs(std::vector<KeySpec>& k) {
  using enum Knob;
  static const std::pair<std::string_view, Knob> knobs[] = {
      {"time.mass_scaling", kSmallerIsAccurate},
      {"time.time_scaling", kSmallerIsAccurate},
      {"time.safety", kSmallerIsAccurate},
      {"time.time_step", kSmallerIsAccurate},
      {"time.neighbour_skin", kListed},  // exact lists at any skin: a check, not a bias
      {"grains.count", kLargerIsAccurate},
      {"stroke.increments", kLargerIsAccurate},
      {"fem.nodes_per_side", kLargerIsAccurate},
      {"fem.element_size", kSmallerIsAccurate},
      {"fem.compressibility", kSmallerIsAccurate},
      {"fem.velocity_tolerance", kSmallerIsAccurate},
      {"fem.force_tolerance", kSmallerIsAccurate},
      {"fem.max_reduction_step", kSmallerIsAccurate},
      {"contact.stiffness_scaling", kLargerIsAccurate},
      {"contact.method", kListed},
      {"contact.tolerance", kSmallerIsAccurate},
      {"contact.max_iterations", kLargerIsAccurate},
      {"liquid.update_interval", kSmallerIsAccurate},
      {"packing.force_tolerance", kSmallerIsAccurate},
      {"coupling.pressure_tolerance", kSmallerIsAccurate},
      {"coupling.displacement_tolerance", kSmallerIsAccurate},
      {"coupling.max_iterations", kLargerIsAccurate},
      {"run.mode", kListed},
  };
  for (const auto& [name, direction] : knobs) {
    bool found = false;
    for (auto& spec : k)
      if (spec.full_name() == name) {
        spec.knob = direction;
        found = true;
      }
    if (!found)
      throw std::logic_error("approximation knob " + std::string(name) + " is not a declared key");
  }
}

}  // namespace mushy::schema

namespace mushy {

// The presets of run.fidelity. Their measured error and cost on the shipped cases:
// docs/accuracy.md (and `mushy validate`). Only knobs that mean the same in every scene are set.
const std::vector<PresetValue>* fidelity_preset(std::string_view name) {
  static const std::vector<PresetValue> fast = {{"time.mass_scaling", "1e8"},
                                                {"time.safety", "0.3"}};
  static const std::vector<PresetValue> standard = {{"time.mass_scaling", "1e7"},
                                                    {"time.safety", "0.3"}};
  static const std::vector<PresetValue> accurate = {{"time.mass_scaling", "1e6"},
                                                    {"time.safety", "0.1"}};
  if (name == "fast") return &fast;
  if (name == "default") return &standard;
  if (name == "accurate") return &accurate;
  return nullptr;
}

}  // namespace mushy
