// Vehicle profiles: the built-in files, parsing and the errors on bad input.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "hhpso/error.hpp"
#include "hhpso/vehicle_profile.hpp"

using namespace hhpso;

TEST(VehicleProfile, BuiltinsAreTheShippedFiles) {
  const auto names = VehicleProfile::builtin_names();
  ASSERT_EQ(names, (std::vector<std::string>{"crazyflie", "generic"}));
  for (const auto& name : names) {
    const VehicleProfile compiled_in = VehicleProfile::builtin(name);
    const VehicleProfile file =
        VehicleProfile::load(std::string(HHPSO_SOURCE_DIR) + "/data/vehicles/" + name + ".json");
    EXPECT_EQ(compiled_in.name, name);
    EXPECT_EQ(compiled_in.v_max, file.v_max);
    EXPECT_EQ(compiled_in.a_max, file.a_max);
    EXPECT_EQ(compiled_in.yaw_rate_max, file.yaw_rate_max);
    EXPECT_EQ(compiled_in.scale, file.scale);
    // Every limit says where it comes from.
    for (const char* key : {"v_max", "a_max", "yaw_rate_max_deg"})
      EXPECT_TRUE(compiled_in.sources.count(key)) << name << " " << key;
  }
  const VehicleProfile cf = VehicleProfile::builtin("crazyflie");
  EXPECT_EQ(cf.scale, 0.1);
  EXPECT_EQ(cf.v_max, 1.0);
  EXPECT_NEAR(cf.a_max, 9.81 * std::tan(20 * M_PI / 180), 0.01);
  EXPECT_NEAR(cf.yaw_rate_max, M_PI / 2, 1e-12);
  EXPECT_EQ(VehicleProfile::builtin("generic").scale, 1.0);
}

TEST(VehicleProfile, ParsesAndRoundTrips) {
  const VehicleProfile p = VehicleProfile::from_json(
      R"({"name": "mine", "limits": {"v_max": 2, "a_max": 3, "yaw_rate_max": 1.5}, "scale": 0.5})");
  EXPECT_EQ(p.name, "mine");
  EXPECT_EQ(p.v_max, 2);
  EXPECT_EQ(p.a_max, 3);
  EXPECT_EQ(p.yaw_rate_max, 1.5);
  EXPECT_EQ(p.scale, 0.5);
  const VehicleProfile q = VehicleProfile::from_json(p.to_json());
  EXPECT_EQ(q.v_max, p.v_max);
  EXPECT_EQ(q.yaw_rate_max, p.yaw_rate_max);
  EXPECT_EQ(q.scale, p.scale);
}

TEST(VehicleProfile, BadInputNamesTheField) {
  auto message = [](const std::string& text) {
    try {
      VehicleProfile::from_json(text);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(R"({"limits": {"v_max": -1, "a_max": 3, "yaw_rate_max": 1}})")
                .find("limits.v_max must be in (0, 1000], got -1"),
            std::string::npos);
  EXPECT_NE(message(R"({"limits": {"v_max": 1, "a_max": 3}})").find("yaw_rate_max"), std::string::npos);
  EXPECT_NE(message(R"({"limits": {"v_max": 1, "a_max": 3, "yaw_rate_max": 1, "vmax": 2}})")
                .find("limits.vmax is not a known key"),
            std::string::npos);
  EXPECT_NE(message(R"({"mass": 1, "limits": {}})").find("mass is not a known key"), std::string::npos);
  EXPECT_NE(message(R"({"limits": {"v_max": 1, "a_max": 3, "yaw_rate_max": 1, "vmax": 2}})")
                .find(R"((did you mean "v_max"?))"),
            std::string::npos);
  EXPECT_NE(
      message(R"({"limits": {"v_max": "fast", "a_max": 3, "yaw_rate_max": 1}})").find("limits.v_max must be a number"),
      std::string::npos);
  EXPECT_NE(message("{oops").find("malformed JSON"), std::string::npos);
  EXPECT_NE(message(R"({"scale": 0, "limits": {"v_max": 1, "a_max": 3, "yaw_rate_max": 1}})")
                .find("scale must be in (0, 1000000] and at least 1e-06, got 0"),
            std::string::npos);
  EXPECT_THROW(VehicleProfile::builtin("jumbo"), InvalidInput);
  EXPECT_THROW(VehicleProfile::named_or_file("/no/such/profile.json"), InvalidInput);
  EXPECT_THROW(VehicleProfile::load("/no/such/profile.json"), InvalidInput);
}

TEST(VehicleProfile, BuiltinsHaveABodyAndAControllerThatRoundTrip) {
  for (const std::string& name : VehicleProfile::builtin_names()) {
    const VehicleProfile p = VehicleProfile::builtin(name);
    ASSERT_TRUE(p.has_body) << name;
    EXPECT_GT(p.body.mass, 0.0);
    // Thrust-to-weight above 1.5: the vehicle can hover and manoeuvre.
    const double max_thrust = 4 * p.body.k_f * p.body.max_rotor_speed * p.body.max_rotor_speed;
    EXPECT_GT(max_thrust / (p.body.mass * 9.81), 1.5) << name;
    EXPECT_TRUE(p.sources.count("body.mass")) << name;
    const VehicleProfile q = VehicleProfile::from_json(p.to_json());
    ASSERT_TRUE(q.has_body);
    EXPECT_EQ(q.body.inertia[2], p.body.inertia[2]);
    EXPECT_EQ(q.controller.k_omega, p.controller.k_omega);
  }
  const VehicleProfile cf = VehicleProfile::builtin("crazyflie");
  EXPECT_NEAR(cf.body.inertia[0], 1.395e-5, 1e-12);
  EXPECT_NEAR(cf.body.arm_length, 0.046, 1e-12);
}

TEST(VehicleProfile, BadBodyNamesTheField) {
  const std::string limits = R"("limits": {"v_max": 1, "a_max": 3, "yaw_rate_max": 1})";
  const std::string body = R"("body": {"mass": 1, "inertia": [0.01, 0.01, 0.02], "arm_length": 0.2, "k_f": 1e-5,
      "k_m": 1e-7, "motor_time_constant": 0.02, "max_rotor_speed": 900, "drag_coefficient": 0.1,
      "collision_radius": 0.3})";
  const std::string controller = R"("controller": {"k_x": 16, "k_v": 8, "k_R": 300, "k_omega": 35})";
  EXPECT_TRUE(VehicleProfile::from_json("{" + limits + "," + body + "," + controller + "}").has_body);
  auto message = [](const std::string& text) {
    try {
      VehicleProfile::from_json(text);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{" + limits + "," + body + "}").find("together"), std::string::npos);
  std::string bad = body;
  bad.replace(bad.find("\"mass\": 1"), 9, "\"mass\": -1");
  EXPECT_NE(message("{" + limits + "," + bad + "," + controller + "}").find("body.mass must be in (0, 10000], got -1"),
            std::string::npos);
  // Absurd but finite numbers (1e308) would abort inside ODE: each is refused, named.
  for (const char* field : {"\"arm_length\": ", "\"k_m\": ", "\"k_f\": ", "\"drag_coefficient\": ",
                            "\"max_rotor_speed\": ", "\"collision_radius\": "}) {
    bad = body;
    const std::size_t at = bad.find(field) + std::string(field).size();
    bad.replace(at, bad.find_first_of(",}", at) - at, "1e308");
    const std::string name = std::string(field).substr(1, std::string(field).size() - 4);
    EXPECT_NE(message("{" + limits + "," + bad + "," + controller + "}").find("body." + name + " must be in "),
              std::string::npos)
        << name << ": " << message("{" + limits + "," + bad + "," + controller + "}");
  }
  bad = body;
  bad.replace(bad.find("[0.01, 0.01, 0.02]"), 18, "[0.01, 0.02]");
  EXPECT_NE(message("{" + limits + "," + bad + "," + controller + "}").find("body.inertia"), std::string::npos);
  EXPECT_NE(message("{" + limits + "," + body + R"(, "controller": {"k_x": 16, "k_v": 8, "k_R": 300})" + "}")
                .find("controller.k_omega is required"),
            std::string::npos);
}

TEST(VehicleProfile, ControllerTypeAndMellingerGains) {
  const VehicleProfile cf = VehicleProfile::builtin("crazyflie");
  EXPECT_EQ(cf.controller.type, "mellinger");
  ASSERT_TRUE(cf.controller.has_mellinger);
  // The firmware's kp_xy = 0.4 N/m at its CF_MASS = 0.027 kg.
  EXPECT_NEAR(cf.controller.mellinger.kp_xy, 0.4 / 0.027, 0.01);
  EXPECT_TRUE(cf.sources.count("controller.mellinger"));
  EXPECT_EQ(VehicleProfile::builtin("generic").controller.type, "se3");
  const VehicleProfile q = VehicleProfile::from_json(cf.to_json());
  EXPECT_EQ(q.controller.type, "mellinger");
  EXPECT_EQ(q.controller.mellinger.kR_z, cf.controller.mellinger.kR_z);
  EXPECT_EQ(q.controller.mellinger.i_range_m_z, cf.controller.mellinger.i_range_m_z);

  auto message = [](const std::string& text) {
    try {
      VehicleProfile::from_json(text);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  auto with = [&](const std::string& from, const std::string& to) {
    std::string text = cf.to_json();
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  EXPECT_NE(message(with("\"type\": \"mellinger\"", "\"type\": \"pid\""))
                .find("controller.type must be se3 or mellinger, got 'pid'"),
            std::string::npos);
  EXPECT_NE(message(with("\"type\": \"mellinger\"", "\"type\": 3")).find("controller.type must be a string"),
            std::string::npos);
  EXPECT_NE(message(with("\"kp_xy\"", "\"kp_xyz\"")).find("controller.mellinger.kp_xyz is not a known key"),
            std::string::npos);
  EXPECT_NE(message(with("\"ki_z\": ", "\"ki_z\": -")).find("controller.mellinger.ki_z must be in [0, 1000000]"),
            std::string::npos);
  VehicleProfile no_gains = cf;
  no_gains.controller.has_mellinger = false;
  EXPECT_THROW(no_gains.validate(), InvalidInput);
}
