// Every key `mushy keys` sends to a service reaches the service that uses it (issue 12): with a
// valid non-default value, the real service process, set up over the real contract, echoes the
// key with the value the orchestrator sent (SetupReply.parameters, read back from the scene or
// backend it built; compared by orchestrator/setup/echo_text.h). keys_reach_wire_test checks
// the step before: key -> setup field.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <vector>

#include "orchestrator/scheme/rigid_dies_scheme.h"
#include "orchestrator/setup/case_setup.h"
#include "orchestrator/setup/echo_text.h"
#include "proto/wire/child_process.h"
#include "proto/wire/client.h"
#include "proto/wire/errors.h"
#include "run_command.h"
#include "service_process.h"
#include "support/case_schema.h"
#include "tests/support/non_default_values.h"

namespace mushy::orchestrator {
namespace {

using Overrides = std::vector<std::string>;

// Small setups: few grains pack in well under a second (16: the default 4 x 4 metrics.grid
// needs as many grains as cells).
const Overrides kPlane = {"grains.count=16", "fem.backend=\"kinematic\""};
const Overrides kCapsule3D = {"grains.count=16", "fem.backend=\"kinematic\"",
                              "geometry.dimension=\"axisymmetric\"", "grains.shape=\"spheroid\"",
                              "grains.solid_fraction=\"40 %\""};
const Overrides kBillet3D = {"grains.count=16",
                             "packing.max_steps=20000",
                             "run.mode=\"none\"",
                             "geometry.dimension=\"axisymmetric\"",
                             "geometry.magnet_width=\"4 mm\"",
                             "geometry.magnet_height=\"4 mm\"",
                             "grains.shape=\"sphere\"",
                             "grains.aspect_ratio=1",
                             "grains.solid_fraction=\"50 %\"",
                             "liquid.model=\"cells-volume\"",
                             "liquid.bulk_modulus=\"10000 MPa\"",
                             "packing.method=\"hcp-quench\"",
                             "packing.settle_steps=10"};
const Overrides kDealii = {"fem.backend=\"dealii\""};

// The DEM keys the plane-strain capsule (the default scene) does not take, and the scene that
// does: the 3D-only keys. Tested to be exactly the DEM keys the plane scene does not echo.
// random-relax at the default 80 % pushes grains out of the cavity, a packing now
// refused (docs/accuracy.md, issue 14): packing.method is echoed from a sparser plane scene.
const Overrides kPlaneSparse = {"grains.count=16", "fem.backend=\"kinematic\"",
                                "grains.solid_fraction=\"60 %\""};

const std::map<std::string, const Overrides*>& dem_elsewhere() {
  static const std::map<std::string, const Overrides*> m = {
      {"liquid.drag_coefficient", &kCapsule3D},    // 3D drag [4.25]
      {"liquid.viscous_moment", &kCapsule3D},      // 3D viscous moment [6.6]
      {"packing.settle_steps", &kBillet3D},        // 3D billet settling
      {"liquid.global_bulk_modulus", &kBillet3D},  // 3D billet cells
      {"liquid.cavitation_pressure", &kBillet3D},  // 3D billet cells
      {"liquid.update_interval", &kBillet3D},      // 3D billet cells
  };
  return m;
}

// DEM keys that pick the scene: no other value is taken with the rest of the scene unchanged
// (axisymmetric needs 3D grains), so they are checked across the scenes' own echoes instead.
const std::set<std::string> kDemPicksScene = {"geometry.dimension", "grains.shape"};

// FEM keys no backend echoes: the deal.II backend turns them into the capsule's outer size
// (fem.capsule_width / capsule_height, echoed), the value itself is not held; the case reader
// turns geometry.magnet_aspect_ratio into geometry.magnet_width / magnet_height (echoed).
const std::set<std::string> kFemNotHeld = {"fem.wall_thickness", "fem.capsule_volume_rate",
                                           "geometry.magnet_aspect_ratio"};
// DEM keys the orchestrator folds into other fields: contact.stiffness_scaling multiplies the
// stiffnesses sent (contact.normal_stiffness / tangential_stiffness, echoed as scaled;
// tests/support/case_setup_test.cc checks the product).
const std::set<std::string> kDemNotHeld = {"contact.stiffness_scaling"};

struct Service : e2e::ServiceProcess {
  explicit Service(const std::string& exe) : ServiceProcess(exe, exe, "keys_echo") {}
};

ParamList echo_of(const v1::SetupReply& r) {
  ParamList out;
  for (const auto& p : r.parameters()) out.emplace_back(p.key(), p.value());
  return out;
}

v1::SetupReply fem_setup_reply(const v1::FemSetup& s) {
  Service fem("fem_" + s.backend());
  fem.client.hello(v1::ROLE_FEM);
  v1::Envelope e;
  *e.mutable_fem_setup() = s;
  return fem.ask(e).setup_reply();
}

// The outline the DEM packs in, as a run gives it: the kinematic FEM's undeformed interface,
// or the billet's outline of the rigid dies (run.mode = none).
v1::InterfaceState packing_interface(const Case& c) {
  const RunSettings settings = make_run_settings(c);
  if (settings.mode == CouplingMode::kNone)
    return RigidDiesScheme(c, settings).packing_interface({});
  v1::FemSetup f = make_fem_setup(c);
  f.set_backend("kinematic");
  return fem_setup_reply(f).interface();
}

// The setup `which` of case `c` sent to its service; the echo, or the service's refusal.
struct Answer {
  std::optional<ParamList> echo;
  std::string error;
  v1::FemSetup fem;
  v1::DemSetup dem;
};

Answer ask(WireSetup which, const Case& c) {
  Answer a{std::nullopt, "", make_fem_setup(c), make_dem_setup(c)};
  try {
    if (which == WireSetup::kFem) {
      a.echo = echo_of(fem_setup_reply(a.fem));
    } else {
      *a.dem.mutable_initial_interface() = packing_interface(c);
      Service dem("dem_service");
      dem.client.hello(v1::ROLE_DEM);
      v1::Envelope e;
      *e.mutable_dem_setup() = a.dem;
      a.echo = echo_of(dem.ask(e).setup_reply());
    }
  } catch (const wire::RemoteError& e) {
    a.error = e.remote_message();
  } catch (const std::invalid_argument& e) {  // make_run_settings: refused before any service
    a.error = std::string("orchestrator: ") + e.what();
  }
  return a;
}

const google::protobuf::Message& setup_of(WireSetup which, const Answer& a) {
  return which == WireSetup::kFem ? static_cast<const google::protobuf::Message&>(a.fem) : a.dem;
}

// The scene (case overrides) a key of setup `which` is checked in.
const Overrides& scene_of(const KeySpec& k, WireSetup which) {
  if (which == WireSetup::kDem) {
    if (k.full_name() == "packing.method") return kPlaneSparse;  // echoed by kPlane too
    const auto it = dem_elsewhere().find(k.full_name());
    return it == dem_elsewhere().end() ? kPlane : *it->second;
  }
  for (const WireTarget& t : k.wire)
    if (t.setup == WireSetup::kFem && t.field.starts_with("dealii.")) return kDealii;
  return kPlane;  // the kinematic backend
}

// Every key an echo lists is a declared key of that service, with the value that was sent
// (an optional field left unset: whatever the service defaulted it to).
void expect_echo_as_sent(const Answer& a, WireSetup which) {
  ASSERT_TRUE(a.echo) << "the scene itself is refused: " << a.error;
  for (const auto& [key, value] : *a.echo) {
    const KeySpec* k = find_key_spec(key);
    ASSERT_NE(k, nullptr) << "echoed " << key << ", not a case key";
    const auto sent = expected_echo(*k, which, setup_of(which, a));
    ASSERT_TRUE(sent) << "echoed " << key << ", which this service is not sent";
    if (*sent != "unset") {
      EXPECT_EQ(value, *sent) << key;
    }
  }
}

bool feeds(const KeySpec& k, WireSetup which) {
  for (const WireTarget& t : k.wire)
    if (t.setup == which) return true;
  return false;
}

TEST(KeysEcho, EveryKeyIsEchoedWithItsValueByTheServiceThatUsesIt) {
  // Per scene and setup: the echo of the scene as it is, the value each key is changed from.
  std::map<std::pair<const Overrides*, WireSetup>, Answer> base;
  const auto base_answer = [&](const Overrides& o, WireSetup which) -> const Answer& {
    auto it = base.find({&o, which});
    if (it == base.end()) {
      it = base.emplace(std::pair{&o, which}, ask(which, Case::from_string("", "t.toml", o))).first;
      expect_echo_as_sent(it->second, which);
    }
    return it->second;
  };
  int checked = 0;
  for (const KeySpec& k : case_schema()) {
    for (const WireSetup which : {WireSetup::kFem, WireSetup::kDem}) {
      if (!feeds(k, which)) continue;
      const std::string key = k.full_name();
      SCOPED_TRACE(key + (which == WireSetup::kFem ? " (FEM)" : " (DEM)"));
      const Overrides& scene = scene_of(k, which);
      const Case base_case = Case::from_string("", "t.toml", scene);
      const Answer& a0 = base_answer(scene, which);
      ASSERT_TRUE(a0.echo) << "the scene itself is refused: " << a0.error;
      if (which == WireSetup::kDem && kDemPicksScene.contains(key)) {
        std::set<std::string> values;
        for (const Overrides* o : {&kPlane, &kCapsule3D, &kBillet3D})
          values.insert(echoed(*base_answer(*o, which).echo, key).value_or("(not echoed)"));
        EXPECT_FALSE(values.contains("(not echoed)"));
        EXPECT_GE(values.size(), 2u) << "every scene echoes the same " << key;
        ++checked;
        continue;
      }
      if ((which == WireSetup::kFem && kFemNotHeld.contains(key)) ||
          (which == WireSetup::kDem && kDemNotHeld.contains(key))) {
        EXPECT_FALSE(echoed(*a0.echo, key)) << "listed as not held, but echoed";
        continue;
      }
      const std::string before = *expected_echo(k, which, setup_of(which, a0));
      // The first value that changes what the key sends and that the service accepts.
      bool done = false;
      std::string refused;
      for (const std::string& value : candidates(k, base_case)) {
        const auto c = case_with(k, value, scene);
        if (!c) continue;
        const Answer probe{{}, "", make_fem_setup(*c), make_dem_setup(*c)};
        const std::string sent = *expected_echo(k, which, setup_of(which, probe));
        if (sent == before) continue;
        const Answer a = ask(which, *c);
        if (!a.echo) {
          refused += "\n  " + value + ": " + a.error;
          continue;
        }
        expect_echo_as_sent(a, which);
        EXPECT_EQ(echoed(*a.echo, key).value_or("(not echoed)"), sent) << key << " = " << value;
        done = true;
        break;
      }
      EXPECT_TRUE(done) << "no non-default value of " << key << " was taken" << refused;
      ++checked;
    }
  }
  EXPECT_GT(checked, 80);
}

// The exceptions above are exactly the keys the default scenes do not echo.
TEST(KeysEcho, TheExceptionsAreExactlyTheKeysNotEchoed) {
  const Case plane = Case::from_string("", "t.toml", kPlane);
  const Answer dem = ask(WireSetup::kDem, plane);
  const Answer kinematic = ask(WireSetup::kFem, plane);
  const Answer dealii = ask(WireSetup::kFem, Case::from_string("", "t.toml", kDealii));
  ASSERT_TRUE(dem.echo && kinematic.echo && dealii.echo)
      << dem.error << kinematic.error << dealii.error;
  std::set<std::string> dem_missing, dem_expected = kDemNotHeld, fem_missing,
                                     fem_expected = kFemNotHeld;
  for (const auto& [key, scene] : dem_elsewhere()) dem_expected.insert(key);
  for (const KeySpec& k : case_schema()) {
    const std::string key = k.full_name();
    if (feeds(k, WireSetup::kDem) && !echoed(*dem.echo, key)) dem_missing.insert(key);
    if (feeds(k, WireSetup::kFem) && !echoed(*kinematic.echo, key) && !echoed(*dealii.echo, key))
      fem_missing.insert(key);
  }
  EXPECT_EQ(dem_missing, dem_expected);
  EXPECT_EQ(fem_missing, fem_expected);
}

}  // namespace
}  // namespace mushy::orchestrator
