// Every declared case key reaches the wire field it declares (support/case_schema.h WireTarget),
// and every field of FemSetup / DemSetup is fed by a key or listed as filled otherwise: a key
// declared but never sent, or a field no key feeds, fails here and not in a run.
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "orchestrator/setup/case_setup.h"
#include "orchestrator/setup/wire_fields.h"
#include "support/case.h"
#include "support/case_schema.h"
#include "tests/support/non_default_values.h"

namespace mushy::orchestrator {
namespace {

namespace pb = google::protobuf;

const pb::Message& setup_of(WireSetup w, const v1::FemSetup& f, const v1::DemSetup& d) {
  return w == WireSetup::kFem ? static_cast<const pb::Message&>(f) : d;
}

TEST(KeysReachWire, EveryKeyChangesTheFieldItDeclares) {
  const Case base = Case::from_string("", "t.toml");
  const v1::FemSetup fem0 = make_fem_setup(base);
  const v1::DemSetup dem0 = make_dem_setup(base);
  int sent = 0;
  for (const KeySpec& k : case_schema()) {
    const std::string key = k.full_name();
    SCOPED_TRACE(key);
    EXPECT_TRUE(k.orchestrator_only != !k.wire.empty())
        << "a key is sent to a setup field (to_dem / to_fem) or read by the orchestrator alone "
           "(for_orchestrator), exactly one of the two";
    // The first valid value that changes every declared field (a hook, e.g. run.mode -> scene,
    // changes its field for some values only); orchestrator-only: the first valid value.
    bool valid = false, reached = false;
    std::string missed;
    for (const std::string& value : candidates(k, base)) {
      const auto c = case_with(k, value);
      if (!c) continue;
      valid = true;
      const v1::FemSetup fem = make_fem_setup(*c);
      const v1::DemSetup dem = make_dem_setup(*c);
      if (key == "run.fidelity") {
        // A preset reaches the wire through the knobs it sets: exactly as the knobs set by hand.
        const std::string name = value.front() == '"' ? value.substr(1, value.size() - 2) : value;
        const auto* preset = fidelity_preset(name);
        ASSERT_NE(preset, nullptr) << value;
        std::vector<std::string> sets;
        for (const auto& p : *preset) sets.push_back(p.key + "=" + p.toml);
        const Case by_hand = Case::from_string("", "t.toml", sets);
        EXPECT_TRUE(pb::util::MessageDifferencer::Equals(fem, make_fem_setup(by_hand))) << value;
        EXPECT_TRUE(pb::util::MessageDifferencer::Equals(dem, make_dem_setup(by_hand))) << value;
        reached = true;
        break;
      }
      if (k.orchestrator_only) {
        EXPECT_TRUE(pb::util::MessageDifferencer::Equals(fem, fem0)) << key << " = " << value;
        EXPECT_TRUE(pb::util::MessageDifferencer::Equals(dem, dem0)) << key << " = " << value;
        reached = true;
        break;
      }
      missed.clear();
      for (const WireTarget& t : k.wire) {
        const auto& before = setup_of(t.setup, fem0, dem0);
        if (field_text(before, t.field) == field_text(setup_of(t.setup, fem, dem), t.field))
          missed += " " + before.GetDescriptor()->name() + "." + t.field + " (" + key + " = " +
                    value + ")";
      }
      if (missed.empty()) {
        reached = true;
        break;
      }
    }
    ASSERT_TRUE(valid) << "no non-default value of " << key << " validates on its own";
    EXPECT_TRUE(reached) << key << " never reached" << missed;
    if (k.orchestrator_only) continue;
    ++sent;
  }
  EXPECT_GT(sent, 80);  // the DEM and FEM keys
}

void leaf_fields(const pb::Descriptor& d, const std::string& prefix,
                 std::vector<std::string>& out) {
  for (int i = 0; i < d.field_count(); ++i) {
    const pb::FieldDescriptor* f = d.field(i);
    const std::string path = prefix + f->name();
    const std::string full =
        d.name() == "DemSetup" || d.name() == "FemSetup" ? d.name() + "." + path : std::string();
    if (std::find(kSetupFieldsWithoutKey.begin(), kSetupFieldsWithoutKey.end(), full) !=
        kSetupFieldsWithoutKey.end())
      continue;
    if (f->type() == pb::FieldDescriptor::TYPE_MESSAGE && !f->is_repeated())
      leaf_fields(*f->message_type(), path + ".", out);
    else
      out.push_back(path);
  }
}

TEST(KeysReachWire, EverySetupFieldIsFedByAKey) {
  for (WireSetup w : {WireSetup::kFem, WireSetup::kDem}) {
    const pb::Descriptor& d =
        w == WireSetup::kFem ? *v1::FemSetup::descriptor() : *v1::DemSetup::descriptor();
    std::set<std::string> fed;
    for (const KeySpec& k : case_schema())
      for (const WireTarget& t : k.wire)
        if (t.setup == w) fed.insert(t.field);
    std::vector<std::string> fields;
    leaf_fields(d, "", fields);
    EXPECT_GT(fields.size(), 20u);
    for (const auto& f : fields)
      EXPECT_TRUE(fed.count(f)) << d.name() << "." << f
                                << " is fed by no case key (declare one, or list the field in "
                                   "kSetupFieldsWithoutKey with why)";
  }
}

TEST(KeysReachWire, UnsetOptionalKeysLeaveTheirFieldUnset) {
  const Case c = Case::from_string("", "t.toml");
  const v1::DemSetup d = make_dem_setup(c);
  const v1::FemSetup f = make_fem_setup(c);
  EXPECT_FALSE(d.liquid().has_cavity_bulk_modulus());
  EXPECT_FALSE(d.liquid().has_cavitation_pressure());
  EXPECT_FALSE(d.liquid().has_drag_moment_coefficient());  // viscous_moment = auto
  EXPECT_FALSE(d.time().has_time_step());
  EXPECT_FALSE(f.dealii().has_wall_thickness());
  EXPECT_FALSE(f.dealii().has_capsule_width());
}

}  // namespace
}  // namespace mushy::orchestrator
