// The controller interface: the factory picks the profile's controller or the one named,
// and refuses unknown names.
#include "hhpso/controller.hpp"

#include <string>

#include <gtest/gtest.h>

#include "hhpso/error.hpp"

namespace hhpso {
namespace {

TEST(Controller, MakeFollowsTheProfileOrTheNameGiven) {
  EXPECT_EQ(Controller::make(VehicleProfile::builtin("generic"))->type(), "se3");
  EXPECT_EQ(Controller::make(VehicleProfile::builtin("crazyflie"))->type(), "mellinger");
  EXPECT_EQ(Controller::make(VehicleProfile::builtin("crazyflie"), "se3")->type(), "se3");
  EXPECT_EQ(Controller::make(VehicleProfile::builtin("generic"), "mellinger")->type(), "mellinger");
}

TEST(Controller, UnknownTypeIsInvalidInputNamingIt) {
  try {
    Controller::make(VehicleProfile::builtin("generic"), "pid");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("'pid'"), std::string::npos) << e.what();
  }
}

TEST(Controller, BothHoldHoverAtRestOnTarget) {
  for (const char* type : {"se3", "mellinger"}) {
    const VehicleProfile v = VehicleProfile::builtin("crazyflie");
    auto c = Controller::make(v, type);
    BodyState s;
    TrajectorySample ref;
    ref.position = s.position;
    const ControlOutput out = c->update(s, ref, 0.001);
    EXPECT_NEAR(out.thrust, v.body.mass * Controller::kGravity, 1e-12) << type;
    EXPECT_NEAR(out.moment.norm(), 0.0, 1e-15) << type;
    EXPECT_EQ(out.attitude_error, 0.0) << type;
  }
}

}  // namespace
}  // namespace hhpso
