#pragma once
// The options structs bound from their field tables (hhpso/option_fields.hpp): one typed
// property per field, a keyword constructor, a repr, and the table itself as Python objects
// (OptionField) that pyhhpso.planner reads to check its keyword options. A field added to a
// table is thereby bound, documented and accepted by pyhhpso.plan with no edit here.

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "common.hpp"
#include "hhpso/detail/format.hpp"
#include "hhpso/error.hpp"
#include "hhpso/option_fields.hpp"

namespace hhpso_py {

/// One field of an options table as Python sees it (pyhhpso._core.OptionField).
struct FieldDescription {
  std::string name;
  /// "real", "integer", "flag", "optional real" (None allowed), "optional flag" or "choice".
  std::string kind;
  std::string doc;
  std::vector<std::string> choices;  ///< the names a choice takes (empty otherwise)
  double minimum, maximum;           ///< the range (-inf, inf when unbounded)
  bool minimum_open;                 ///< the value must exceed minimum
};

/// The range as the docs print it: ">= 0", "in (0, 1]", "" for any value.
inline std::string range_text(const hhpso::FieldRange& r) {
  using hhpso::detail::num;
  const bool lo = std::isfinite(r.min), hi = std::isfinite(r.max);
  if (lo && hi) return std::string("in ") + (r.min_open ? "(" : "[") + num(r.min, 17) + ", " + num(r.max, 17) + "]";
  if (lo) return (r.min_open ? "> " : ">= ") + num(r.min, 17);
  if (hi) return "<= " + num(r.max, 17);
  return "";
}

template <class S>
std::vector<FieldDescription> describe_fields() {
  std::vector<FieldDescription> out;
  for (const hhpso::OptionField<S>& f : S::fields()) {
    FieldDescription d{f.name, "", f.doc, {}, f.range.min, f.range.max, f.range.min_open};
    std::visit(
        [&](const auto& member) {
          using M = std::decay_t<decltype(member)>;
          if constexpr (std::is_same_v<M, double S::*>) d.kind = "real";
          else if constexpr (std::is_same_v<M, int S::*> || std::is_same_v<M, long S::*>) d.kind = "integer";
          else if constexpr (std::is_same_v<M, bool S::*>) d.kind = "flag";
          else if constexpr (std::is_same_v<M, std::optional<double> S::*>) d.kind = "optional real";
          else if constexpr (std::is_same_v<M, std::optional<bool> S::*>) d.kind = "optional flag";
          else {
            d.kind = "choice";
            d.choices = member.names;
          }
        },
        f.member);
    out.push_back(std::move(d));
  }
  return out;
}

/// The class docstring: `summary`, then one line per field with its range.
template <class S>
std::string fields_doc(const std::string& summary) {
  std::string doc = summary;
  while (!doc.empty() && doc.back() == '\n') doc.pop_back();
  doc += "\n\nFields:\n";
  for (const hhpso::OptionField<S>& f : S::fields()) {
    const std::string range = range_text(f.range);
    doc += "  " + f.name + ": " + f.doc + (range.empty() ? "" : " (" + range + ")") + "\n";
  }
  return doc;
}

/// How a bound field's setter takes its value: Typed by pybind11's conversion (the range is
/// checked by validate()), or Checked at once (kind and range, ValueError naming the field),
/// for a class whose every assignment must be checked on the spot.
enum class FieldSetter { Typed, Checked };

/// Binds every field of S's table on `cls` as a typed read-write property. A choice is read
/// and written by name; its setter's error names the field as `prefix.name`.
template <class S>
void bind_fields(py::class_<S>& cls, const std::string& prefix, FieldSetter setter = FieldSetter::Typed) {
  for (const hhpso::OptionField<S>& f : S::fields()) {
    const std::string field = prefix.empty() ? f.name : prefix + "." + f.name;
    const std::string doc = f.doc;
    const hhpso::FieldRange range = f.range;
    std::visit(
        [&](const auto& member) {
          using M = std::decay_t<decltype(member)>;
          if constexpr (std::is_same_v<M, typename hhpso::OptionField<S>::Choice>) {
            cls.def_property(
                f.name.c_str(), [member](const S& s) { return member.get(s); },
                [member, field](S& s, const std::string& name) { member.set(s, name, field); }, doc.c_str());
          } else {
            using V = std::remove_reference_t<decltype(std::declval<S&>().*member)>;
            if constexpr (std::is_same_v<V, int> || std::is_same_v<V, long>) {
              if (setter == FieldSetter::Checked) {
                const long long lo = std::isfinite(range.min)
                                         ? static_cast<long long>(range.min) + (range.min_open ? 1 : 0)
                                         : std::numeric_limits<V>::min();
                const long long hi =
                    std::isfinite(range.max) ? static_cast<long long>(range.max) : std::numeric_limits<V>::max();
                cls.def_property(
                    f.name.c_str(), [member](const S& s) { return s.*member; },
                    [member, field, lo, hi](S& s, const py::handle& v) {
                      s.*member = static_cast<V>(to_integer(v, field.c_str(), lo, hi));
                    },
                    doc.c_str());
                return;
              }
            }
            cls.def_property(
                f.name.c_str(), [member](const S& s) { return s.*member; },
                [member](S& s, const V& v) { s.*member = v; }, doc.c_str());
          }
        },
        f.member);
  }
}

/// `S(**fields)`: the defaults with the given fields set (unknown names are an error naming
/// the class and the valid ones), and a repr listing every field.
/// `extra` names members bound apart from the table that the constructor takes too, and
/// `repr_extra` what the repr shows of them (after the fields, e.g. ", lead_in=<3 points>").
template <class S>
void bind_keyword_init_and_repr(py::class_<S>& cls, const std::string& class_name,
                                const std::vector<std::string>& extra = {},
                                std::function<std::string(const S&)> repr_extra = nullptr) {
  cls.def(py::init([class_name, extra](const py::kwargs& kwargs) {
            py::object self = py::cast(S{});
            std::vector<std::string> names;
            for (const hhpso::OptionField<S>& f : S::fields()) names.push_back(f.name);
            names.insert(names.end(), extra.begin(), extra.end());
            for (const auto& item : kwargs) {
              const std::string key = py::str(item.first);
              if (std::find(names.begin(), names.end(), key) == names.end()) {
                std::string list;
                for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
                throw hhpso::InvalidInput(class_name + ": unknown field '" + hhpso::detail::printable(key) + "'" +
                                          hhpso::detail::did_you_mean(key, names) + "; valid fields: " + list);
              }
              self.attr(item.first) = item.second;
            }
            return self.cast<S>();
          }),
          ("The defaults, with the fields given as keywords set (" + class_name + ".fields lists them).").c_str());
  cls.def("__repr__", [class_name, repr_extra](const py::object& self) {
    std::string text = class_name + "(";
    bool first = true;
    for (const hhpso::OptionField<S>& f : S::fields()) {
      text += (first ? "" : ", ") + f.name + "=" + py::repr(self.attr(f.name.c_str())).template cast<std::string>();
      first = false;
    }
    if (repr_extra) text += repr_extra(self.cast<const S&>());
    return text + ")";
  });
  cls.def_property_readonly_static(
      "fields", [](const py::object&) { return describe_fields<S>(); },
      "The field table: each field's name, kind, doc and range (OptionField).");
}

/// An options class bound whole from its table: keyword constructor, fields, repr.
template <class S>
py::class_<S> bind_options(py::module_& m, const std::string& class_name, const std::string& prefix,
                           const std::string& summary) {
  py::class_<S> cls(m, class_name.c_str(), fields_doc<S>(summary).c_str());
  bind_keyword_init_and_repr(cls, class_name);
  bind_fields(cls, prefix);
  return cls;
}

}  // namespace hhpso_py
