#include "hhpso/result.hpp"

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hhpso/error.hpp"
#include "hhpso/limits.hpp"
#include "hhpso/problem.hpp"
#include "hhpso/types.hpp"
#include "json_document.hpp"

namespace hhpso {

namespace {

using json = nlohmann::json;

// How each C++ type a Result holds is written, and read back with an error naming the key
// (`name`, as "result.objectives.f1_length").

json value_json(const std::string& v) { return v; }
json value_json(std::uint64_t v) { return v; }
json value_json(bool v) { return v; }
json value_json(int v) { return v; }
json value_json(long v) { return v; }
json value_json(double v) { return v; }
json value_json(const std::vector<double>& v) { return v; }
json value_json(const Points& p) {
  json a = json::array();
  for (Eigen::Index i = 0; i < p.rows(); ++i) a.push_back({p(i, 0), p(i, 1), p(i, 2)});
  return a;
}

double number(const json& v, const std::string& name) {
  if (!v.is_number()) throw InvalidInput(name + " must be a number");
  return v.get<double>();
}

void read_value(const json& v, const std::string& name, std::string& out) {
  if (!v.is_string()) throw InvalidInput(name + " must be a string");
  out = v.get<std::string>();
}
void read_value(const json& v, const std::string& name, std::uint64_t& out) {
  if (!v.is_number_integer() || (!v.is_number_unsigned() && v.get<long long>() < 0))
    throw InvalidInput(name + " must be an integer >= 0");
  out = v.get<std::uint64_t>();
}
void read_value(const json& v, const std::string& name, bool& out) {
  if (!v.is_boolean()) throw InvalidInput(name + " must be true or false");
  out = v.get<bool>();
}
void read_value(const json& v, const std::string& name, double& out) { out = number(v, name); }
void read_value(const json& v, const std::string& name, int& out) { out = static_cast<int>(number(v, name)); }
void read_value(const json& v, const std::string& name, long& out) { out = static_cast<long>(number(v, name)); }
void read_value(const json& a, const std::string& name, std::vector<double>& out) {
  if (!a.is_array()) throw InvalidInput(name + " must be a list of numbers");
  out.clear();
  out.reserve(a.size());
  for (const json& v : a) {
    if (!v.is_number()) throw InvalidInput(name + " must be a list of numbers");
    out.push_back(v.get<double>());
  }
}
void read_value(const json& a, const std::string& name, Points& p) {
  if (!a.is_array()) throw InvalidInput(name + " must be a list of [x, y, z]");
  p.resize(static_cast<Eigen::Index>(a.size()), 3);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const json& row = a[i];
    if (!row.is_array() || row.size() != 3) throw InvalidInput(name + "[" + std::to_string(i) + "] must be [x, y, z]");
    for (int c = 0; c < 3; ++c) {
      if (!row[c].is_number()) throw InvalidInput(name + "[" + std::to_string(i) + "] must hold numbers");
      p(static_cast<Eigen::Index>(i), c) = row[c].get<double>();
    }
  }
}

/// One key of Result's JSON: the object it sits in (a group, or the top level) and how it
/// is written and read back. to_json and from_json both walk kResultKeys, so a key is
/// declared once.
struct ResultKey {
  const char* group;  ///< "" for a top-level key
  const char* name;
  /// false: a result written before the key existed lacks it, and reads with the default.
  bool required;
  std::function<json(const Result&)> write;
  /// Sets the key's member from its value; empty for a key only written (derived).
  std::function<void(const json& value, const std::string& name, Result&)> read;
};

/// The groups, the objects keys sit in: a missing optional one reads as all its defaults.
struct ResultGroup {
  const char* name;
  bool required;
};
const ResultGroup kResultGroups[] = {
    {"objectives", true}, {"constraints", true}, {"certification", false}, {"history", true}};

/// A key for the member `access(result)` returns (a generic lambda, so that one accessor
/// serves the writer, on a const Result, and the reader).
template <class Access>
ResultKey member_key(const char* group, const char* name, Access access, bool required = true) {
  return {group, name, required, [access](const Result& r) { return value_json(access(r)); },
          [access](const json& v, const std::string& n, Result& r) { read_value(v, n, access(r)); }};
}

/// A clearance written as null when infinite or not measured, and read back as `if_null`
/// (of the result read so far: certified is read before the certification group).
template <class Access, class IfNull>
ResultKey clearance_key(const char* name, Access access, IfNull if_null) {
  return {"certification", name, true,
          [access](const Result& r) {
            const double v = access(r);
            return std::isfinite(v) ? json(v) : json(nullptr);
          },
          [access, if_null](const json& v, const std::string& n, Result& r) {
            access(r) = v.is_null() ? if_null(r) : number(v, n);
          }};
}

/// Every key of Result's JSON, in the order from_json reads (and reports errors in).
const std::vector<ResultKey>& result_keys() {
  static const std::vector<ResultKey> keys = {
      member_key("", "algorithm", [](auto& r) -> auto& { return r.algorithm; }),
      member_key("", "seed", [](auto& r) -> auto& { return r.seed; }),
      member_key("", "scenario", [](auto& r) -> auto& { return r.scenario; }),
      member_key("", "success", [](auto& r) -> auto& { return r.evaluation.success; }),
      member_key("", "strict_success", [](auto& r) -> auto& { return r.evaluation.strict_success; }),
      {"", "fitness", true, [](const Result& r) { return json(r.fitness()); }, nullptr},
      member_key("", "constraint_value", [](auto& r) -> auto& { return r.evaluation.constraint_value; }),
      member_key("objectives", "f1_length", [](auto& r) -> auto& { return r.evaluation.f1_length; }),
      member_key("objectives", "f2_altitude", [](auto& r) -> auto& { return r.evaluation.f2_altitude; }),
      member_key("objectives", "f3_radar", [](auto& r) -> auto& { return r.evaluation.f3_radar; }),
      member_key("objectives", "f4_missile", [](auto& r) -> auto& { return r.evaluation.f4_missile; }),
      member_key("objectives", "f5_smoothness", [](auto& r) -> auto& { return r.evaluation.f5_smoothness; }),
      member_key("objectives", "objective", [](auto& r) -> auto& { return r.evaluation.objective; }),
      member_key("constraints", "g1_climb", [](auto& r) -> auto& { return r.evaluation.g1_climb; }),
      member_key("constraints", "g2_glide", [](auto& r) -> auto& { return r.evaluation.g2_glide; }),
      member_key("constraints", "g3_turn", [](auto& r) -> auto& { return r.evaluation.g3_turn; }),
      member_key("constraints", "g4_altitude", [](auto& r) -> auto& { return r.evaluation.g4_altitude; }),
      member_key("constraints", "h1_nfz", [](auto& r) -> auto& { return r.evaluation.h1_nfz; }),
      member_key("constraints", "first_segment_in_nfz",
                 [](auto& r) -> auto& { return r.evaluation.first_segment_in_nfz; }),
      member_key("constraints", "min_polyline_clearance",
                 [](auto& r) -> auto& { return r.evaluation.min_polyline_clearance; }),
      // A result written before certification existed reads as not certified.
      member_key(
          "", "certified", [](auto& r) -> auto& { return r.certification.certified; }, false),
      // null: no zone (+inf) for the zones' clearance; not measured for the terrain's.
      clearance_key(
          "zone_clearance", [](auto& r) -> auto& { return r.certification.zone_clearance; },
          [](const Result& r) { return r.certification.certified ? INFINITY : NAN; }),
      clearance_key(
          "terrain_clearance", [](auto& r) -> auto& { return r.certification.terrain_clearance; },
          [](const Result&) { return NAN; }),
      member_key("certification", "nearest_zone", [](auto& r) -> auto& { return r.certification.nearest_zone; }),
      member_key("", "waypoints", [](auto& r) -> auto& { return r.waypoints; }),
      member_key("", "control_points", [](auto& r) -> auto& { return r.control_points; }),
      member_key("", "evaluations", [](auto& r) -> auto& { return r.evaluations; }),
      member_key("", "time_s", [](auto& r) -> auto& { return r.time_s; }),
      member_key("history", "fitness", [](auto& r) -> auto& { return r.history_fitness; }),
      member_key("history", "constraint_value", [](auto& r) -> auto& { return r.history_constraint_value; }),
      member_key(
          "history", "iterations", [](auto& r) -> auto& { return r.iterations; }, false),
      member_key(
          "history", "restart", [](auto& r) -> auto& { return r.restart; }, false),
  };
  return keys;
}

/// The object `group` of the document (the document itself for ""), or nullptr when an
/// optional group is missing.
const json* group_of(const json& doc, const std::string& group) {
  if (group.empty()) return &doc;
  const auto it = doc.find(group);
  if (it == doc.end()) {
    for (const ResultGroup& g : kResultGroups)
      if (group == g.name && !g.required) return nullptr;
    throw InvalidInput("result: missing key '" + group + "'");
  }
  if (!it->is_object()) throw InvalidInput("result." + group + " must be an object");
  return &*it;
}

}  // namespace

std::string Result::to_json(int indent) const {
  json j;
  for (const ResultKey& k : result_keys()) (*k.group ? j[k.group][k.name] : j[k.name]) = k.write(*this);
  return j.dump(indent);
}

Result Result::from_json(const std::string& text) {
  json j;
  try {
    // One history entry per iteration: lists as long as the planner may run.
    j = detail::parse_json_document(text, "document", std::size_t{Limits::kMaxIterations} + 1);
  } catch (const InvalidInput& e) {
    throw InvalidInput(detail::printable(std::string("result: ") + e.what()));
  }
  if (!j.is_object()) throw InvalidInput("result: the document must be a JSON object");
  Result r;
  for (const ResultKey& k : result_keys()) {
    if (!k.read) continue;
    const json* group = group_of(j, k.group);
    if (!group) continue;
    const std::string where = *k.group ? std::string("result.") + k.group : std::string("result");
    const auto it = group->find(k.name);
    if (it == group->end()) {
      if (k.required) throw InvalidInput(where + ": missing key '" + k.name + "'");
      continue;
    }
    k.read(*it, where + "." + k.name, r);
  }
  if (r.history_fitness.size() != r.history_constraint_value.size())
    throw InvalidInput("result.history.fitness and constraint_value must have equal length");
  return r;
}

Result make_result(const Problem& problem, const double* xi, const std::string& algorithm, std::uint64_t seed) {
  const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(xi, problem.dimension());
  Result r;
  r.algorithm = algorithm;
  r.seed = seed;
  r.scenario = problem.scenario().name;
  r.control_points = problem.control_polygon(v);
  r.waypoints = problem.waypoints(v);
  r.evaluation = problem.evaluate(v);
  return r;
}

bool better_result(const Result& a, const Result& b) {
  if (a.evaluation.strict_success != b.evaluation.strict_success) return a.evaluation.strict_success;
  if (a.evaluation.success != b.evaluation.success) return a.evaluation.success;
  const double fa = a.fitness(), fb = b.fitness();
  if (fa != fb) return fa < fb;
  return a.restart < b.restart;
}

}  // namespace hhpso
