// Bindings of hhpso/violations.hpp: ViolationKind, Violation, ConstraintTerms and the
// functions that list a path's (or a world's) violations.

#include "hhpso/violations.hpp"
#include "common.hpp"

namespace hhpso_py {

using hhpso::ConstraintTerms;
using hhpso::CostModel;
using hhpso::Violation;
using hhpso::ViolationKind;

namespace {

hhpso::Points lead_in_of(const py::handle& obj) {
  return obj.is_none() ? hhpso::Points(0, 3) : to_points(obj, "lead_in", 0);
}

py::dict violation_dict(const Violation& v) {
  py::dict d;
  d["kind"] = hhpso::violation_kind_name(v.kind);
  d["index"] = v.index;
  d["zone"] = v.zone;
  d["value"] = v.value;
  d["measured"] = v.measured;
  d["limit"] = v.limit;
  return d;
}

}  // namespace

void bind_violations(py::module_& m) {
  py::enum_<ViolationKind>(m, "ViolationKind", R"doc(
Which constraint a Violation breaks: Climb, Glide (g1, g2: a segment), Turn, Altitude (g3,
g4: a waypoint), ZoneWaypoint (h1: an interior waypoint in a zone), ZoneSegment,
TerrainSegment (the strict checks: a segment touching a zone, a segment less than H_safe
above the terrain), and the world's StartClearance, GoalClearance, ClimbDistance,
GlideDistance, StartZoneClearance, GoalZoneClearance (an end within the vehicle's collision
radius of zone `zone`): no path can be strictly successful. `key` is its short name.)doc")
      .value("Climb", ViolationKind::Climb)
      .value("Glide", ViolationKind::Glide)
      .value("Turn", ViolationKind::Turn)
      .value("Altitude", ViolationKind::Altitude)
      .value("ZoneWaypoint", ViolationKind::ZoneWaypoint)
      .value("ZoneSegment", ViolationKind::ZoneSegment)
      .value("TerrainSegment", ViolationKind::TerrainSegment)
      .value("StartClearance", ViolationKind::StartClearance)
      .value("GoalClearance", ViolationKind::GoalClearance)
      .value("ClimbDistance", ViolationKind::ClimbDistance)
      .value("GlideDistance", ViolationKind::GlideDistance)
      .value("StartZoneClearance", ViolationKind::StartZoneClearance)
      .value("GoalZoneClearance", ViolationKind::GoalZoneClearance)
      .def_property_readonly(
          "key", [](ViolationKind k) { return hhpso::violation_kind_name(k); },
          "the short name: climb, glide, turn, altitude, zone_waypoint, ...");

  py::class_<Violation>(m, "Violation", R"doc(
One broken constraint where it breaks: `kind`, `index` (the segment i -> i + 1 or the
waypoint; -1 for the world), `zone` (ZoneWaypoint, ZoneSegment, StartZoneClearance, GoalZoneClearance; else -1), `value` (> 0, how
far it is broken: the term whose largest is the evaluation's g, 1 for a zone, metres for the
world's kinds), `measured` (the slope, turning angle, clearance or horizontal distance) and
`limit` (alpha(z_i), beta(z_i), theta_max, H_safe or the distance needed); NaN for zones.)doc")
      .def_readonly("kind", &Violation::kind)
      .def_readonly("index", &Violation::index)
      .def_readonly("zone", &Violation::zone)
      .def_readonly("value", &Violation::value)
      .def_readonly("measured", &Violation::measured)
      .def_readonly("limit", &Violation::limit)
      .def("to_dict", &violation_dict, "The violation as a dict (kind as its key).")
      .def("__repr__", [](const Violation& v) {
        std::ostringstream s;
        s << "Violation(" << hhpso::violation_kind_name(v.kind) << ", index=" << v.index;
        if (v.zone >= 0) s << ", zone=" << v.zone;
        s << ", value=" << v.value << ")";
        return s.str();
      });

  py::class_<ConstraintTerms>(m, "ConstraintTerms", R"doc(
Every term of the constraints along a path, as the cost model computes it: per segment
(n - 1) climb = s_i - alpha(z_i), glide = beta(z_i) - s_i, climb_limit, glide_limit,
segment_clearance (the lowest clearance along it, exact); per waypoint (n) turn =
theta_i - theta_max (NaN where the model sees no turn), altitude = H_safe - clearance,
clearance, zone (the lowest-indexed zone holding it, -1 none); per zone k zone_waypoints[k]
(the waypoints inside it) and zone_segments[k] (the segments touching it: the planner's
exact segment-zone test). The largest of each is the evaluation's g.)doc")
      .def_readonly("climb", &ConstraintTerms::climb)
      .def_readonly("glide", &ConstraintTerms::glide)
      .def_readonly("climb_limit", &ConstraintTerms::climb_limit)
      .def_readonly("glide_limit", &ConstraintTerms::glide_limit)
      .def_readonly("turn", &ConstraintTerms::turn)
      .def_readonly("altitude", &ConstraintTerms::altitude)
      .def_readonly("clearance", &ConstraintTerms::clearance)
      .def_readonly("zone_waypoints", &ConstraintTerms::zone_waypoints)
      .def_readonly("zone", &ConstraintTerms::zone)
      .def_readonly("segment_clearance", &ConstraintTerms::segment_clearance)
      .def_readonly("zone_segments", &ConstraintTerms::zone_segments)
      .def_readonly("zone_source", &ConstraintTerms::zone_source,
                    "per zone k, its index in the scenario file (violations name zones by it)")
      .def_readonly("h_safe", &ConstraintTerms::h_safe)
      .def_readonly("theta_max", &ConstraintTerms::theta_max)
      .def(
          "violations", [](const ConstraintTerms& t) { return hhpso::violations(t); },
          "The violations these terms hold (as violations() of the path).");

  m.def(
      "constraint_terms",
      [](const CostModel& model, const py::handle& waypoints, const py::handle& lead_in) {
        const hhpso::Points w = to_points(waypoints, "waypoints", 2);
        const hhpso::Points l = lead_in_of(lead_in);
        py::gil_scoped_release release;
        return hhpso::constraint_terms(model, w, l);
      },
      py::arg("model"), py::arg("waypoints"), py::arg("lead_in") = py::none(),
      "The ConstraintTerms of an (n, 3) waypoint array flown after lead_in ((k, 3) or None).");
  m.def(
      "violations",
      [](const CostModel& model, const py::handle& waypoints, const py::handle& lead_in) {
        const hhpso::Points w = to_points(waypoints, "waypoints", 2);
        const hhpso::Points l = lead_in_of(lead_in);
        py::gil_scoped_release release;
        return hhpso::violations(model, w, l);
      },
      py::arg("model"), py::arg("waypoints"), py::arg("lead_in") = py::none(),
      "Every Violation of the path, by kind (in ViolationKind's order), then index, then zone: "
      "empty exactly when model.evaluate(waypoints, lead_in=lead_in).strict_success.");
  m.def("world_violations", &hhpso::world_violations, py::arg("model"),
        "What keeps every path of the model's scenario from strict success: the start or goal "
        "below H_safe (plus the collision radius) or within the collision radius of a zone, a climb or "
        "descent steeper over the straight distance than the limits allow.");
  m.def(
      "worst_violation",
      [](const std::vector<Violation>& v) -> py::object {
        const int i = hhpso::worst_violation(v);
        return i < 0 ? py::object(py::none()) : py::object(py::int_(i));
      },
      py::arg("violations"),
      "The index in a violations() list of the worst: the largest term of CV (max(0, g)^2, h1), "
      "else the strict check that fails; None for an empty list.");
}

}  // namespace hhpso_py
