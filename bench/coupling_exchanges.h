#pragma once
// The messages coupling_bench exchanges, built as the orchestrator and the services build them
// for the chapter-2 scene with the kinematic capsule (cases/plane_strain_capsule_kinematic.toml),
// and the constants they depend on.
#include <cstdint>
#include <string>

#include "mushy/v1/mushy.pb.h"

namespace mushy::bench {

// cases/plane_strain_capsule_kinematic.toml: the exchange of increment 25 of 50.
constexpr std::uint32_t kIncrements = 50;
constexpr std::uint32_t kIncrement = 25;
// Sequence numbers the orchestrator's clients use for it: hello 1, setup 2, advance k -> k + 2.
constexpr std::uint64_t kSequence = kIncrement + 2;
// The real fem_kinematic refuses increments past the last one: a stroke nobody reaches.
constexpr std::uint32_t kEndlessIncrements = 4'000'000'000u;

struct Exchange {
  std::string name;  // "dem", "fem"
  v1::Envelope request;
  v1::Envelope reply;
  v1::Envelope::PayloadCase reply_case;
  v1::Role service_role;
};

// The default case's FemSetup (SI units), as orchestrator/setup builds it.
v1::FemSetup default_fem_setup(std::uint32_t increments);
// Version, sequence kSequence and sender, as the orchestrator's client stamps them.
void stamp(v1::Envelope& e, v1::Role sender);
// "dem" or "fem"; throws naming the allowed ones otherwise.
const Exchange& exchange(const std::string& name);

}  // namespace mushy::bench
