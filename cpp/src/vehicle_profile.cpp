#include "hhpso/vehicle_profile.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "hhpso/error.hpp"
#include "json_document.hpp"

namespace hhpso {

// The built-in profiles' JSON text, generated at build time from pyhhpso/data/vehicles/
// (vehicle_profiles_builtin.cpp in the build tree), so that C++ and Python read one file.
const std::vector<std::pair<std::string, std::string>>& builtin_vehicle_profiles();

namespace {

using Json = nlohmann::json;
constexpr double kDeg = M_PI / 180.0;

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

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
    if (!known.count(it.key())) throw InvalidInput(prefix + it.key() + " is not a known key");
}

}  // namespace

void VehicleProfile::validate() const {
  auto positive = [&](const char* field, double v) {
    if (!(v > 0) || !std::isfinite(v))
      throw InvalidInput("vehicle '" + name + "': " + field + " must be > 0 and finite, got " + num(v));
  };
  positive("scale", scale);
  positive("limits.v_max", v_max);
  positive("limits.a_max", a_max);
  positive("limits.yaw_rate_max", yaw_rate_max);
  if (!has_body) return;
  positive("body.mass", body.mass);
  for (int i = 0; i < 3; ++i) positive(("body.inertia[" + std::to_string(i) + "]").c_str(), body.inertia[i]);
  positive("body.arm_length", body.arm_length);
  positive("body.k_f", body.k_f);
  positive("body.k_m", body.k_m);
  positive("body.motor_time_constant", body.motor_time_constant);
  positive("body.max_rotor_speed", body.max_rotor_speed);
  if (!(body.drag_coefficient >= 0) || !std::isfinite(body.drag_coefficient))
    throw InvalidInput("vehicle '" + name + "': body.drag_coefficient must be >= 0 and finite, got " +
                       num(body.drag_coefficient));
  positive("body.collision_radius", body.collision_radius);
  positive("controller.k_x", controller.k_x);
  positive("controller.k_v", controller.k_v);
  positive("controller.k_R", controller.k_R);
  positive("controller.k_omega", controller.k_omega);
}

VehicleProfile VehicleProfile::from_json(const std::string& text) {
  Json doc;
  try {
    doc = detail::parse_json_document(text, "document");
  } catch (const InvalidInput& e) {
    throw InvalidInput(detail::printable(std::string("vehicle profile: ") + e.what()));
  }
  if (!doc.is_object()) throw InvalidInput("vehicle profile must be a JSON object");
  reject_unknown(doc, {"name", "description", "scale", "limits", "body", "controller", "sources"},
                 "vehicle profile: ");
  VehicleProfile p;
  if (doc.contains("name")) p.name = read_text(doc["name"], "name");
  if (doc.contains("description")) p.description = read_text(doc["description"], "description");
  if (doc.contains("scale")) p.scale = read_number(doc["scale"], "scale");
  if (!doc.contains("limits")) throw InvalidInput("vehicle profile: limits is required");
  const Json& limits = doc["limits"];
  if (!limits.is_object()) throw InvalidInput("limits must be an object");
  reject_unknown(limits, {"v_max", "a_max", "yaw_rate_max", "yaw_rate_max_deg"}, "limits.");
  for (const char* key : {"v_max", "a_max"})
    if (!limits.contains(key)) throw InvalidInput(std::string("limits.") + key + " is required");
  p.v_max = read_number(limits["v_max"], "limits.v_max");
  p.a_max = read_number(limits["a_max"], "limits.a_max");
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
    const std::set<std::string> keys{"mass", "inertia", "arm_length", "k_f", "k_m", "motor_time_constant",
                                     "max_rotor_speed", "drag_coefficient", "collision_radius"};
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
    reject_unknown(c, {"k_x", "k_v", "k_R", "k_omega"}, "controller.");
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
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput("cannot read vehicle profile file '" + path + "'");
  std::stringstream buffer;
  buffer << in.rdbuf();
  try {
    return from_json(buffer.str());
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
  std::ifstream probe(name_or_path);
  if (!probe) return builtin(name_or_path);  // the error lists the built-in names
  return load(name_or_path);
}

std::string VehicleProfile::to_json(int indent) const {
  Json j;
  j["name"] = name;
  j["description"] = description;
  j["scale"] = scale;
  j["limits"] = {{"v_max", v_max}, {"a_max", a_max}, {"yaw_rate_max", yaw_rate_max}};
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
    j["controller"] = {{"k_x", controller.k_x}, {"k_v", controller.k_v}, {"k_R", controller.k_R},
                       {"k_omega", controller.k_omega}};
  }
  j["sources"] = sources;
  return j.dump(indent);
}

}  // namespace hhpso
