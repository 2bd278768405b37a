#include "hhpso/vehicle_profile.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "hhpso/detail/format.hpp"
#include "hhpso/error.hpp"
#include "hhpso/limits.hpp"
#include "json_document.hpp"

namespace hhpso {

// The built-in profiles' JSON text, generated at build time from data/vehicles/
// (vehicle_profiles_builtin.cpp in the build tree), so that C++ and Python read one file.
const std::vector<std::pair<std::string, std::string>>& builtin_vehicle_profiles();

namespace {

using Json = nlohmann::json;
constexpr double kDeg = M_PI / 180.0;

using detail::num;

double read_number(const Json& j, const std::string& path) {
  if (!j.is_number()) throw InvalidInput(path + " must be a number, got " + std::string(j.type_name()));
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw InvalidInput(path + " must be finite, got " + num(v));
  return v;
}

std::string read_text(const Json& j, const std::string& path) {
  if (!j.is_string()) throw InvalidInput(path + " must be a string, got " + std::string(j.type_name()));
  return j.get<std::string>();
}

void reject_unknown(const Json& j, const std::set<std::string>& known, const std::string& prefix) {
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.count(it.key()))
      throw InvalidInput(prefix + it.key() + " is not a known key" + detail::did_you_mean(it.key(), known));
}

// The Mellinger gains by their JSON names (the firmware's parameter names).
const std::vector<std::pair<const char*, double MellingerGains::*>>& mellinger_fields() {
  static const std::vector<std::pair<const char*, double MellingerGains::*>> fields{
      {"kp_xy", &MellingerGains::kp_xy},
      {"kd_xy", &MellingerGains::kd_xy},
      {"ki_xy", &MellingerGains::ki_xy},
      {"i_range_xy", &MellingerGains::i_range_xy},
      {"kp_z", &MellingerGains::kp_z},
      {"kd_z", &MellingerGains::kd_z},
      {"ki_z", &MellingerGains::ki_z},
      {"i_range_z", &MellingerGains::i_range_z},
      {"kR_xy", &MellingerGains::kR_xy},
      {"kw_xy", &MellingerGains::kw_xy},
      {"ki_m_xy", &MellingerGains::ki_m_xy},
      {"i_range_m_xy", &MellingerGains::i_range_m_xy},
      {"kR_z", &MellingerGains::kR_z},
      {"kw_z", &MellingerGains::kw_z},
      {"ki_m_z", &MellingerGains::ki_m_z},
      {"i_range_m_z", &MellingerGains::i_range_m_z},
      {"kd_omega_rp", &MellingerGains::kd_omega_rp}};
  return fields;
}

// Gains that must be > 0 (the others, integral and derivative extras, may be 0).
bool mellinger_gain_required_positive(const std::string& name) {
  return name == "kp_xy" || name == "kd_xy" || name == "kp_z" || name == "kd_z" || name == "kR_xy" || name == "kw_xy" ||
         name == "kR_z" || name == "kw_z";
}

}  // namespace

const std::vector<std::string>& ControllerGains::controller_types() {
  static const std::vector<std::string> types{"se3", "mellinger"};
  return types;
}

void VehicleProfile::validate() const {
  // Each number in (0, hi] (or [0, hi] where 0 is meaningful, or [lo, hi]): Limits says why
  // these bounds keep every simulated force, torque and rate finite.
  auto in_range = [&](const std::string& field, double v, double lo, double hi, bool zero_ok = false) {
    const bool ok = std::isfinite(v) && v <= hi && (zero_ok ? v >= 0 : v > 0) && (v >= lo || (zero_ok && v == 0));
    if (!ok)
      throw InvalidInput("vehicle '" + name + "': " + field + " must be " + (zero_ok ? "in [0, " : "in (0, ") +
                         num(hi) + "]" + (lo > 0 ? " and at least " + num(lo) : std::string()) + ", got " + num(v));
  };
  in_range("scale", scale, Limits::kMinVehicleScale, Limits::kMaxVehicleScale);
  in_range("limits.v_max", v_max, 0, Limits::kMaxVehicleSpeed);
  in_range("limits.a_max", a_max, 0, Limits::kMaxVehicleAcceleration);
  in_range("limits.yaw_rate_max", yaw_rate_max, 0, Limits::kMaxVehicleYawRate);
  if (j_max != 0) in_range("limits.j_max", j_max, 0, Limits::kMaxVehicleJerk);
  if (!has_body) return;
  in_range("body.mass", body.mass, 0, Limits::kMaxVehicleMass);
  for (int i = 0; i < 3; ++i)
    in_range("body.inertia[" + std::to_string(i) + "]", body.inertia[i], Limits::kMinVehicleInertia,
             Limits::kMaxVehicleInertia);
  in_range("body.arm_length", body.arm_length, 0, Limits::kMaxVehicleLength);
  in_range("body.k_f", body.k_f, 0, Limits::kMaxRotorCoefficient);
  in_range("body.k_m", body.k_m, 0, Limits::kMaxRotorCoefficient);
  in_range("body.motor_time_constant", body.motor_time_constant, 0, Limits::kMaxMotorTimeConstant);
  in_range("body.max_rotor_speed", body.max_rotor_speed, 0, Limits::kMaxRotorSpeed);
  in_range("body.drag_coefficient", body.drag_coefficient, 0, Limits::kMaxDragCoefficient, true);
  in_range("body.collision_radius", body.collision_radius, 0, Limits::kMaxVehicleLength);
  in_range("controller.k_x", controller.k_x, 0, Limits::kMaxControllerGain);
  in_range("controller.k_v", controller.k_v, 0, Limits::kMaxControllerGain);
  in_range("controller.k_R", controller.k_R, 0, Limits::kMaxControllerGain);
  in_range("controller.k_omega", controller.k_omega, 0, Limits::kMaxControllerGain);
  const auto& types = ControllerGains::controller_types();
  if (std::find(types.begin(), types.end(), controller.type) == types.end())
    throw InvalidInput("vehicle '" + name + "': controller.type must be se3 or mellinger, got '" + controller.type +
                       "'");
  if (controller.type == "mellinger" && !controller.has_mellinger)
    throw InvalidInput("vehicle '" + name +
                       "': controller.type is mellinger but controller.mellinger (its gains) is missing");
  if (controller.has_mellinger)
    for (const auto& [key, field] : mellinger_fields())
      in_range(std::string("controller.mellinger.") + key, controller.mellinger.*field, 0, Limits::kMaxControllerGain,
               !mellinger_gain_required_positive(key));
}

VehicleProfile VehicleProfile::from_json(const std::string& text) {
  Json doc;
  try {
    doc = detail::parse_json_document(text, "document");
  } catch (const InvalidInput& e) {
    throw InvalidInput(detail::printable(std::string("vehicle profile: ") + e.what()));
  }
  if (!doc.is_object()) throw InvalidInput("vehicle profile must be a JSON object");
  reject_unknown(doc, {"name", "description", "scale", "limits", "body", "controller", "sources"}, "vehicle profile: ");
  VehicleProfile p;
  if (doc.contains("name")) p.name = read_text(doc["name"], "name");
  if (doc.contains("description")) p.description = read_text(doc["description"], "description");
  if (doc.contains("scale")) p.scale = read_number(doc["scale"], "scale");
  if (!doc.contains("limits")) throw InvalidInput("vehicle profile: limits is required");
  const Json& limits = doc["limits"];
  if (!limits.is_object()) throw InvalidInput("limits must be an object");
  reject_unknown(limits, {"v_max", "a_max", "j_max", "yaw_rate_max", "yaw_rate_max_deg"}, "limits.");
  for (const char* key : {"v_max", "a_max"})
    if (!limits.contains(key)) throw InvalidInput(std::string("limits.") + key + " is required");
  p.v_max = read_number(limits["v_max"], "limits.v_max");
  p.a_max = read_number(limits["a_max"], "limits.a_max");
  if (limits.contains("j_max")) {  // optional, but when given a positive number (0 means "none" inside)
    p.j_max = read_number(limits["j_max"], "limits.j_max");
    if (!(p.j_max > 0))
      throw InvalidInput("vehicle '" + p.name + "': limits.j_max must be in (0, " + num(Limits::kMaxVehicleJerk) +
                         "], got " + num(p.j_max));
  }
  const bool rad = limits.contains("yaw_rate_max"), deg = limits.contains("yaw_rate_max_deg");
  if (rad && deg) throw InvalidInput("limits gives both yaw_rate_max and yaw_rate_max_deg");
  if (!rad && !deg) throw InvalidInput("limits.yaw_rate_max (or yaw_rate_max_deg) is required");
  p.yaw_rate_max = rad ? read_number(limits["yaw_rate_max"], "limits.yaw_rate_max")
                       : read_number(limits["yaw_rate_max_deg"], "limits.yaw_rate_max_deg") * kDeg;
  if (doc.contains("body") != doc.contains("controller"))
    throw InvalidInput("vehicle profile: body and controller must be given together");
  if (doc.contains("body")) {
    const Json& b = doc["body"];
    if (!b.is_object()) throw InvalidInput("body must be an object");
    const std::set<std::string> keys{"mass",
                                     "inertia",
                                     "arm_length",
                                     "k_f",
                                     "k_m",
                                     "motor_time_constant",
                                     "max_rotor_speed",
                                     "drag_coefficient",
                                     "collision_radius"};
    reject_unknown(b, keys, "body.");
    for (const auto& key : keys)
      if (!b.contains(key)) throw InvalidInput("body." + key + " is required");
    const Json& inertia = b["inertia"];
    if (!inertia.is_array() || inertia.size() != 3)
      throw InvalidInput("body.inertia must be an array of 3 numbers [Ixx, Iyy, Izz]");
    for (int i = 0; i < 3; ++i) p.body.inertia[i] = read_number(inertia[i], "body.inertia[" + std::to_string(i) + "]");
    p.body.mass = read_number(b["mass"], "body.mass");
    p.body.arm_length = read_number(b["arm_length"], "body.arm_length");
    p.body.k_f = read_number(b["k_f"], "body.k_f");
    p.body.k_m = read_number(b["k_m"], "body.k_m");
    p.body.motor_time_constant = read_number(b["motor_time_constant"], "body.motor_time_constant");
    p.body.max_rotor_speed = read_number(b["max_rotor_speed"], "body.max_rotor_speed");
    p.body.drag_coefficient = read_number(b["drag_coefficient"], "body.drag_coefficient");
    p.body.collision_radius = read_number(b["collision_radius"], "body.collision_radius");
    const Json& c = doc["controller"];
    if (!c.is_object()) throw InvalidInput("controller must be an object");
    reject_unknown(c, {"type", "k_x", "k_v", "k_R", "k_omega", "mellinger"}, "controller.");
    if (c.contains("type")) p.controller.type = read_text(c["type"], "controller.type");
    if (c.contains("mellinger")) {
      const Json& m = c["mellinger"];
      if (!m.is_object()) throw InvalidInput("controller.mellinger must be an object");
      std::set<std::string> keys;
      for (const auto& [key, field] : mellinger_fields()) keys.insert(key);
      reject_unknown(m, keys, "controller.mellinger.");
      for (const auto& [key, field] : mellinger_fields()) {
        const std::string path = std::string("controller.mellinger.") + key;
        if (!m.contains(key)) throw InvalidInput(path + " is required");
        p.controller.mellinger.*field = read_number(m[key], path);
      }
      p.controller.has_mellinger = true;
    }
    for (const char* key : {"k_x", "k_v", "k_R", "k_omega"})
      if (!c.contains(key)) throw InvalidInput(std::string("controller.") + key + " is required");
    p.controller.k_x = read_number(c["k_x"], "controller.k_x");
    p.controller.k_v = read_number(c["k_v"], "controller.k_v");
    p.controller.k_R = read_number(c["k_R"], "controller.k_R");
    p.controller.k_omega = read_number(c["k_omega"], "controller.k_omega");
    p.has_body = true;
  }
  if (doc.contains("sources")) {
    const Json& s = doc["sources"];
    if (!s.is_object()) throw InvalidInput("sources must be an object of strings");
    for (auto it = s.begin(); it != s.end(); ++it) p.sources[it.key()] = read_text(it.value(), "sources." + it.key());
  }
  p.validate();
  return p;
}

VehicleProfile VehicleProfile::load(const std::string& path) {
  const std::string text = detail::read_document_file(path, "vehicle profile file");
  try {
    return from_json(text);
  } catch (const InvalidInput& e) {
    throw InvalidInput(path + ": " + e.what());
  }
}

std::vector<std::string> VehicleProfile::builtin_names() {
  std::vector<std::string> names;
  for (const auto& [name, text] : builtin_vehicle_profiles()) names.push_back(name);
  return names;
}

VehicleProfile VehicleProfile::builtin(const std::string& name) {
  std::string known;
  for (const auto& [n, text] : builtin_vehicle_profiles()) {
    if (n == name) return from_json(text);
    known += (known.empty() ? "" : ", ") + n;
  }
  throw InvalidInput("vehicle '" + name + "' is not a built-in profile (" + known + ") or a profile file");
}

VehicleProfile VehicleProfile::named_or_file(const std::string& name_or_path) {
  for (const auto& [n, text] : builtin_vehicle_profiles())
    if (n == name_or_path) return from_json(text);
  std::error_code ec;  // not opened: a FIFO would block the probe
  if (!std::filesystem::exists(name_or_path, ec)) return builtin(name_or_path);  // the error lists the built-in names
  return load(name_or_path);
}

std::string VehicleProfile::to_json(int indent) const {
  Json j;
  j["name"] = name;
  j["description"] = description;
  j["scale"] = scale;
  j["limits"] = {{"v_max", v_max}, {"a_max", a_max}, {"yaw_rate_max", yaw_rate_max}};
  if (has_j_max()) j["limits"]["j_max"] = j_max;
  if (has_body) {
    j["body"] = {{"mass", body.mass},
                 {"inertia", {body.inertia[0], body.inertia[1], body.inertia[2]}},
                 {"arm_length", body.arm_length},
                 {"k_f", body.k_f},
                 {"k_m", body.k_m},
                 {"motor_time_constant", body.motor_time_constant},
                 {"max_rotor_speed", body.max_rotor_speed},
                 {"drag_coefficient", body.drag_coefficient},
                 {"collision_radius", body.collision_radius}};
    j["controller"] = {{"type", controller.type},
                       {"k_x", controller.k_x},
                       {"k_v", controller.k_v},
                       {"k_R", controller.k_R},
                       {"k_omega", controller.k_omega}};
    if (controller.has_mellinger) {
      Json m;
      for (const auto& [key, field] : mellinger_fields()) m[key] = controller.mellinger.*field;
      j["controller"]["mellinger"] = m;
    }
  }
  j["sources"] = sources;
  return j.dump(indent);
}

}  // namespace hhpso
