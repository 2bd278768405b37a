#include "hhpso/result.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "hhpso/error.hpp"
#include "hhpso/limits.hpp"
#include "hhpso/problem.hpp"
#include "json_document.hpp"

namespace hhpso {

namespace {

using json = nlohmann::json;

json points_json(const Points& p) {
  json a = json::array();
  for (Eigen::Index i = 0; i < p.rows(); ++i) a.push_back({p(i, 0), p(i, 1), p(i, 2)});
  return a;
}

const json& field(const json& j, const char* key, const std::string& where) {
  auto it = j.find(key);
  if (it == j.end()) throw InvalidInput(where + ": missing key '" + key + "'");
  return *it;
}

double number(const json& j, const char* key, const std::string& where) {
  const json& v = field(j, key, where);
  if (!v.is_number()) throw InvalidInput(where + "." + key + " must be a number");
  return v.get<double>();
}

bool boolean(const json& j, const char* key, const std::string& where) {
  const json& v = field(j, key, where);
  if (!v.is_boolean()) throw InvalidInput(where + "." + key + " must be true or false");
  return v.get<bool>();
}

Points points_from(const json& j, const char* key, const std::string& where) {
  const json& a = field(j, key, where);
  const std::string name = where + "." + key;
  if (!a.is_array()) throw InvalidInput(name + " must be a list of [x, y, z]");
  Points p(static_cast<Eigen::Index>(a.size()), 3);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const json& row = a[i];
    if (!row.is_array() || row.size() != 3) throw InvalidInput(name + "[" + std::to_string(i) + "] must be [x, y, z]");
    for (int c = 0; c < 3; ++c) {
      if (!row[c].is_number()) throw InvalidInput(name + "[" + std::to_string(i) + "] must hold numbers");
      p(static_cast<Eigen::Index>(i), c) = row[c].get<double>();
    }
  }
  return p;
}

std::vector<double> numbers_from(const json& j, const char* key, const std::string& where) {
  const json& a = field(j, key, where);
  if (!a.is_array()) throw InvalidInput(where + "." + key + " must be a list of numbers");
  std::vector<double> out;
  out.reserve(a.size());
  for (const json& v : a) {
    if (!v.is_number()) throw InvalidInput(where + "." + key + " must be a list of numbers");
    out.push_back(v.get<double>());
  }
  return out;
}

}  // namespace

std::string Result::to_json(int indent) const {
  const Evaluation& e = evaluation;
  json j;
  j["algorithm"] = algorithm;
  j["seed"] = seed;
  j["scenario"] = scenario;
  j["success"] = e.success;
  j["strict_success"] = e.strict_success;
  j["certified"] = certification.certified;
  j["fitness"] = fitness();
  j["constraint_value"] = e.constraint_value;
  j["objectives"] = {{"f1_length", e.f1_length},   {"f2_altitude", e.f2_altitude},     {"f3_radar", e.f3_radar},
                     {"f4_missile", e.f4_missile}, {"f5_smoothness", e.f5_smoothness}, {"objective", e.objective}};
  j["constraints"] = {{"g1_climb", e.g1_climb},
                      {"g2_glide", e.g2_glide},
                      {"g3_turn", e.g3_turn},
                      {"g4_altitude", e.g4_altitude},
                      {"h1_nfz", e.h1_nfz},
                      {"first_segment_in_nfz", e.first_segment_in_nfz},
                      {"min_polyline_clearance", e.min_polyline_clearance}};
  const auto finite_or_null = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  j["certification"] = {{"zone_clearance", finite_or_null(certification.zone_clearance)},
                        {"nearest_zone", certification.nearest_zone},
                        {"terrain_clearance", finite_or_null(certification.terrain_clearance)}};
  j["waypoints"] = points_json(waypoints);
  j["control_points"] = points_json(control_points);
  j["evaluations"] = evaluations;
  j["time_s"] = time_s;
  j["history"] = {{"fitness", history_fitness},
                  {"constraint_value", history_constraint_value},
                  {"iterations", iterations},
                  {"restart", restart}};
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
  const std::string w = "result";
  Result r;
  const json& alg = field(j, "algorithm", w);
  if (!alg.is_string()) throw InvalidInput("result.algorithm must be a string");
  r.algorithm = alg.get<std::string>();
  const json& seed = field(j, "seed", w);
  if (!seed.is_number_integer() ||
      (seed.is_number_integer() && !seed.is_number_unsigned() && seed.get<long long>() < 0))
    throw InvalidInput("result.seed must be an integer >= 0");
  r.seed = seed.get<std::uint64_t>();
  const json& sc = field(j, "scenario", w);
  if (!sc.is_string()) throw InvalidInput("result.scenario must be a string");
  r.scenario = sc.get<std::string>();

  Evaluation& e = r.evaluation;
  e.success = boolean(j, "success", w);
  e.strict_success = boolean(j, "strict_success", w);
  e.constraint_value = number(j, "constraint_value", w);
  const json& o = field(j, "objectives", w);
  if (!o.is_object()) throw InvalidInput("result.objectives must be an object");
  const std::string wo = "result.objectives";
  e.f1_length = number(o, "f1_length", wo);
  e.f2_altitude = number(o, "f2_altitude", wo);
  e.f3_radar = number(o, "f3_radar", wo);
  e.f4_missile = number(o, "f4_missile", wo);
  e.f5_smoothness = number(o, "f5_smoothness", wo);
  e.objective = number(o, "objective", wo);
  const json& c = field(j, "constraints", w);
  if (!c.is_object()) throw InvalidInput("result.constraints must be an object");
  const std::string wc = "result.constraints";
  e.g1_climb = number(c, "g1_climb", wc);
  e.g2_glide = number(c, "g2_glide", wc);
  e.g3_turn = number(c, "g3_turn", wc);
  e.g4_altitude = number(c, "g4_altitude", wc);
  e.h1_nfz = static_cast<int>(number(c, "h1_nfz", wc));
  e.first_segment_in_nfz = static_cast<int>(number(c, "first_segment_in_nfz", wc));
  e.min_polyline_clearance = number(c, "min_polyline_clearance", wc);

  // A result written before certification existed reads as not certified.
  if (j.contains("certified")) r.certification.certified = boolean(j, "certified", w);
  if (j.contains("certification")) {
    const json& cj = j["certification"];
    const std::string wz = "result.certification";
    if (!cj.is_object()) throw InvalidInput(wz + " must be an object");
    // null: no zone (+inf) for the zones' clearance; not measured for the terrain's.
    const auto clearance = [&](const char* key, double if_null) {
      return cj.contains(key) && cj[key].is_null() ? if_null : number(cj, key, wz);
    };
    r.certification.zone_clearance = clearance("zone_clearance", r.certification.certified ? INFINITY : NAN);
    r.certification.terrain_clearance = clearance("terrain_clearance", NAN);
    r.certification.nearest_zone = static_cast<int>(number(cj, "nearest_zone", wz));
  }
  r.waypoints = points_from(j, "waypoints", w);
  r.control_points = points_from(j, "control_points", w);
  r.evaluations = static_cast<long>(number(j, "evaluations", w));
  r.time_s = number(j, "time_s", w);
  const json& h = field(j, "history", w);
  if (!h.is_object()) throw InvalidInput("result.history must be an object");
  const std::string wh = "result.history";
  r.history_fitness = numbers_from(h, "fitness", wh);
  r.history_constraint_value = numbers_from(h, "constraint_value", wh);
  if (r.history_fitness.size() != r.history_constraint_value.size())
    throw InvalidInput("result.history.fitness and constraint_value must have equal length");
  if (h.contains("iterations")) r.iterations = static_cast<int>(number(h, "iterations", wh));
  if (h.contains("restart")) r.restart = static_cast<int>(number(h, "restart", wh));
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
