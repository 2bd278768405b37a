// Bindings of hhpso/evaluation.hpp and hhpso/cost.hpp: Evaluation, CostModel.

#include "hhpso/cost.hpp"
#include "common.hpp"
#include "hhpso/evaluation.hpp"

namespace hhpso_py {

using hhpso::CostModel;
using hhpso::Evaluation;

/// The breakdown as a dict: the 14 keys of the issue, then fitness (at the final penalty
/// r = 10), conditions_met, first_segment_in_nfz and min_polyline_clearance.
static py::dict evaluation_dict(const Evaluation& e) {
  py::dict d;
  d["f1_length"] = e.f1_length;
  d["f2_altitude"] = e.f2_altitude;
  d["f3_radar"] = e.f3_radar;
  d["f4_missile"] = e.f4_missile;
  d["f5_smoothness"] = e.f5_smoothness;
  d["g1_climb"] = e.g1_climb;
  d["g2_glide"] = e.g2_glide;
  d["g3_turn"] = e.g3_turn;
  d["g4_altitude"] = e.g4_altitude;
  d["h1_nfz"] = e.h1_nfz;
  d["constraint_value"] = e.constraint_value;
  d["objective"] = e.objective;
  d["success"] = e.success;
  d["strict_success"] = e.strict_success;
  d["fitness"] = e.fitness(hhpso::kFinalPenalty);
  d["conditions_met"] = e.conditions_met();
  d["first_segment_in_nfz"] = e.first_segment_in_nfz;
  d["min_polyline_clearance"] = e.min_polyline_clearance;
  return d;
}

static Evaluation evaluation_from_dict(const py::dict& d) {
  Evaluation e;
  auto num = [&](const char* k, double& v) {
    if (d.contains(k)) v = d[k].cast<double>();
  };
  num("f1_length", e.f1_length);
  num("f2_altitude", e.f2_altitude);
  num("f3_radar", e.f3_radar);
  num("f4_missile", e.f4_missile);
  num("f5_smoothness", e.f5_smoothness);
  num("g1_climb", e.g1_climb);
  num("g2_glide", e.g2_glide);
  num("g3_turn", e.g3_turn);
  num("g4_altitude", e.g4_altitude);
  num("constraint_value", e.constraint_value);
  num("objective", e.objective);
  num("min_polyline_clearance", e.min_polyline_clearance);
  if (d.contains("h1_nfz")) e.h1_nfz = d["h1_nfz"].cast<int>();
  if (d.contains("success")) e.success = d["success"].cast<bool>();
  if (d.contains("strict_success")) e.strict_success = d["strict_success"].cast<bool>();
  if (d.contains("first_segment_in_nfz")) e.first_segment_in_nfz = d["first_segment_in_nfz"].cast<int>();
  return e;
}

void bind_cost(py::module_& m) {
  m.attr("FINAL_PENALTY") = hhpso::kFinalPenalty;
  m.attr("SUCCESS_MAX_CONSTRAINT_VALUE") = hhpso::kSuccessMaxConstraintValue;
  m.attr("SUCCESS_MIN_CONDITIONS") = hhpso::kSuccessMinConditions;
  m.def("penalty_factor", &hhpso::penalty_factor, py::arg("alpha"), py::arg("i_max"),
        "Eq. 31: r = 10 alpha^2 / I_max^2.");

  py::class_<Evaluation>(m, "Evaluation", R"doc(
The full breakdown of one path: objectives f1..f5 (eq. 8-12), constraints g1..g4 (each
<= 0 when satisfied) and h1 (waypoints inside no-fly zones), the constraint value CV, the
weighted objective F, the paper's success and hhpso's strict success.
)doc")
      .def(py::init<>())
      .def_readwrite("f1_length", &Evaluation::f1_length, "path length / |goal - start|")
      .def_readwrite("f2_altitude", &Evaluation::f2_altitude, "mean height above terrain (m)")
      .def_readwrite("f3_radar", &Evaluation::f3_radar, "sum of radar detection probabilities")
      .def_readwrite("f4_missile", &Evaluation::f4_missile, "sum of missile kill probabilities")
      .def_readwrite("f5_smoothness", &Evaluation::f5_smoothness, "mean turning angle (rad)")
      .def_readwrite("g1_climb", &Evaluation::g1_climb, "max(slope - alpha(z))")
      .def_readwrite("g2_glide", &Evaluation::g2_glide, "max(beta(z) - slope)")
      .def_readwrite("g3_turn", &Evaluation::g3_turn, "max(theta - theta_max) (rad)")
      .def_readwrite("g4_altitude", &Evaluation::g4_altitude, "H_safe - min clearance (m)")
      .def_readwrite("h1_nfz", &Evaluation::h1_nfz, "interior waypoints inside a no-fly zone")
      .def_readwrite("constraint_value", &Evaluation::constraint_value, "CV = sum max(0, g)^2 + h1")
      .def_readwrite("objective", &Evaluation::objective, "F = sum w_k f_k")
      .def_readwrite("success", &Evaluation::success, "paper: CV <= 0.1 and at least 3 of the 5 conditions")
      .def_readwrite("strict_success", &Evaluation::strict_success,
                     "all 5 conditions and the whole polyline clear (FCL) and above H_safe")
      .def_readwrite("first_segment_in_nfz", &Evaluation::first_segment_in_nfz,
                     "first polyline segment touching a zone, -1 if none")
      .def_readwrite("min_polyline_clearance", &Evaluation::min_polyline_clearance,
                     "lowest clearance above terrain along the whole polyline (m)")
      .def(
          "fitness",
          [](const Evaluation& e, const py::handle& r) {
            const double f = e.fitness(to_penalty(r));
            if (!std::isfinite(f))
              throw py::value_error("fitness is not finite: the evaluation holds objective " + number_str(e.objective) +
                                    ", constraint_value " + number_str(e.constraint_value));
            return f;
          },
          py::arg("r") = hhpso::kFinalPenalty, "Penalized fitness F + r * CV (eq. 28-29); r defaults to the final 10.")
      .def("conditions_met", &Evaluation::conditions_met, "How many of g1..g4 <= 0 and h1 == 0 hold (0..5).")
      .def("to_dict", &evaluation_dict, "The breakdown as a dict (JSON-ready).")
      .def("as_dict", &evaluation_dict, "Alias of to_dict().")
      .def(py::pickle([](const Evaluation& e) { return evaluation_dict(e); },
                      [](const py::dict& d) { return evaluation_from_dict(d); }))
      .def("__repr__", [](const Evaluation& e) {
        std::ostringstream s;
        s << "Evaluation(objective=" << e.objective << ", constraint_value=" << e.constraint_value
          << ", success=" << (e.success ? "True" : "False")
          << ", strict_success=" << (e.strict_success ? "True" : "False") << ")";
        return s.str();
      });

  py::class_<CostModel>(m, "CostModel", R"doc(
The five objectives and four constraints of the paper over a list of waypoints, built once
per scenario (broad phase, FCL world). Thread-safe; evaluation releases the GIL.
)doc")
      .def(py::init([](const hhpso::Scenario& scenario) {
             scenario.validate();  // attributes may have been changed from Python
             return std::make_unique<CostModel>(scenario);
           }),
           py::arg("scenario"), py::call_guard<py::gil_scoped_release>(),
           "Validates the scenario (ValueError naming the bad field), then builds the model.")
      .def_property_readonly(
          "scenario", [](const CostModel& c) { return c.scenario(); }, "a copy of the scenario")
      .def_property_readonly("collision_world", &CostModel::collision_world,
                             py::return_value_policy::reference_internal)
      .def(
          "evaluate",
          [](const CostModel& c, const py::handle& waypoints, const py::handle& strict_obj,
             const py::handle& lead_in_obj) {
            const bool strict = to_flag(strict_obj, "strict");
            hhpso::Points w = to_points(waypoints, "waypoints", 2);
            c.check_waypoints(w);
            const hhpso::Points lead_in =
                lead_in_obj.is_none() ? hhpso::Points(0, 3) : to_points(lead_in_obj, "lead_in", 0);
            c.check_lead_in(lead_in);
            py::gil_scoped_release release;
            if (strict) return c.evaluate(w, lead_in);
            Evaluation e;
            c.evaluate(w.data(), static_cast<int>(w.rows()), e);
            if (lead_in.rows() > 0)
              c.add_lead_in_turn(w.data(), static_cast<int>(w.rows()),
                                 CostModel::lead_in_heading(lead_in, w.row(0).transpose()), e);
            return e;
          },
          py::arg("waypoints"), py::arg("strict") = true, py::arg("lead_in") = py::none(),
          "Breakdown of an (n, 3) waypoint array, n >= 2. strict=False skips the "
          "segment-level checks (strict_success stays False), as the optimizer does. "
          "lead_in: (k, 3) points flown before the first waypoint; the turn at the first "
          "waypoint after them joins f5 and g3.")
      .def(
          "polyline_clear",
          [](const CostModel& c, const py::handle& waypoints, Evaluation& out) {
            hhpso::Points w = to_points(waypoints, "waypoints", 2);
            py::gil_scoped_release release;
            return c.polyline_clear(w, out);
          },
          py::arg("waypoints"), py::arg("out"),
          "The strict checks alone: fills out.first_segment_in_nfz and "
          "out.min_polyline_clearance, returns whether both pass.");
}

}  // namespace hhpso_py
