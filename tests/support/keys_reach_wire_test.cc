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

namespace mushy::orchestrator {
namespace {

namespace pb = google::protobuf;

std::string unquoted(std::string s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

// A quantity or number in the key's display unit, as an override writes it.
std::string shown(const KeySpec& k, double si) {
  if (k.kind == KeyKind::kNumber || k.kind == KeyKind::kInteger) return format_double(si);
  return format_double(si / k.unit_factor) + " " + k.unit;
}

// Values to try for `k` other than its default, most likely valid first.
std::vector<std::string> candidates(const KeySpec& k, const Case& base) {
  const std::string key = k.full_name();
  std::vector<std::string> out;
  switch (k.kind) {
    case KeyKind::kEnum:
      for (const auto& v : k.allowed)
        if (v != base.string(key)) out.push_back(v);
      break;
    case KeyKind::kBool:
      out.push_back(base.boolean(key) ? "false" : "true");
      break;
    case KeyKind::kString:
      if (!base.has(key) || unquoted(k.example) != base.string(key))
        out.push_back(unquoted(k.example));
      out.push_back("other-value");
      out.push_back("tcp://127.0.0.1:7777");
      break;
    case KeyKind::kQuantity:
    case KeyKind::kPercent:
    case KeyKind::kNumber:
    case KeyKind::kInteger: {
      if (!base.has(key)) {
        out.push_back(unquoted(k.example));
        break;
      }
      const double d = k.kind == KeyKind::kInteger  ? static_cast<double>(base.integer(key))
                       : k.kind == KeyKind::kNumber ? base.number(key)
                                                    : base.quantity(key);
      std::vector<double> v = k.kind == KeyKind::kInteger
                                  ? std::vector<double>{d + 1, d - 1}
                                  : std::vector<double>{d * 1.5, d * 0.75, d * 1.01};
      if (k.range.lo && k.range.hi) v.push_back(0.5 * (*k.range.lo + *k.range.hi));
      for (double x : {1.0, 0.5, 2.0, -1.0}) v.push_back(x * k.unit_factor);
      for (double x : v)
        if (x != d && k.range.contains(x) && (k.kind != KeyKind::kInteger || x >= 0))
          out.push_back(shown(k, x));
      break;
    }
    case KeyKind::kIntegerList: {
      std::string s = "[";
      for (auto e : base.integer_list(key)) s += (s.size() > 1 ? ", " : "") + std::to_string(e + 1);
      out.push_back(s + "]");
      break;
    }
    case KeyKind::kPercentList:
      out.push_back("[\"0 %\", \"10 %\"]");
      break;
  }
  return out;
}

// The otherwise default case with `k` = `value`; nullopt when that does not validate alone.
std::optional<Case> case_with(const KeySpec& k, const std::string& value) {
  try {
    return Case::from_string("", "t.toml", {k.full_name() + "=" + value});
  } catch (const CaseError&) {
    return std::nullopt;
  }
}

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
