// The two interface kinds of protocol version 2: the meridian profile in axisymmetry, the whole
// section in plane strain; a version-1 whole section in an axisymmetric run is refused by name.
#include "proto/wire/interface_kind.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "proto/wire/protocol.h"

namespace mushy::wire {
namespace {

v1::InterfaceState state(const std::vector<double>& coords, bool meridian) {
  v1::InterfaceState s;
  for (const double v : coords) s.add_coords(v);
  s.set_meridian(meridian);
  const int m = static_cast<int>(coords.size() / 2);
  for (int k = 0; k + (meridian ? 1 : 0) < m; ++k) {
    s.add_segments(k);
    s.add_segments((k + 1) % m);
  }
  return s;
}

// The message of the refusal of `s` ("" when accepted).
std::string refusal(const v1::InterfaceState& s, bool axisymmetric) {
  try {
    check_interface_kind(s, axisymmetric, "where");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

const std::vector<double> kProfile{0, 0, 5e-3, 0, 5e-3, 1e-2, 0, 1e-2};  // ρ, z
const std::vector<double> kWhole{-5e-3, 0, 5e-3, 0, 5e-3, 1e-2, -5e-3, 1e-2};

TEST(InterfaceKind, TheMeridianProfileIsAxisymmetricsAndTheWholeSectionPlaneStrains) {
  EXPECT_GE(kProtocolVersion, 2u);
  EXPECT_EQ(refusal(state(kProfile, true), true), "");
  EXPECT_EQ(refusal(state(kWhole, false), false), "");
  EXPECT_EQ(refusal(v1::InterfaceState{}, true), "");  // no capsule: nothing to check
  const std::string old = refusal(state(kWhole, false), true);
  for (const char* word : {"where", "whole section", "protocol version 1", "meridian = true"})
    EXPECT_NE(old.find(word), std::string::npos) << old;
  EXPECT_NE(refusal(state(kProfile, true), false).find("plane-strain"), std::string::npos);
}

TEST(InterfaceKind, ABadProfileIsRefusedWithWhatIsWrong) {
  // Off the axis at an end, a negative radius, clockwise, closed segments.
  auto off_axis = kProfile;
  off_axis[0] = 1e-4;
  EXPECT_NE(refusal(state(off_axis, true), true).find("start and end on the axis"),
            std::string::npos);
  EXPECT_NE(refusal(state(kWhole, true), true).find("start and end on the axis"),
            std::string::npos);
  auto negative = kProfile;
  negative[2] = -1e-3;
  EXPECT_NE(refusal(state(negative, true), true).find("< 0"), std::string::npos);
  const std::vector<double> clockwise{0, 1e-2, 5e-3, 1e-2, 5e-3, 0, 0, 0};
  EXPECT_NE(refusal(state(clockwise, true), true).find("counter-clockwise"), std::string::npos);
  auto closed = state(kProfile, true);
  closed.add_segments(3);
  closed.add_segments(0);
  EXPECT_NE(refusal(closed, true).find("consecutive pairs"), std::string::npos);
}

}  // namespace
}  // namespace mushy::wire
