#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "hhpso/detail/format.hpp"
#include "hhpso/error.hpp"

namespace hhpso {

/// The range an option's value must lie in. Reals must also be finite; integers are checked
/// against the range's bounds as integers.
struct FieldRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;  ///< the value must exceed min (else it may equal it)

  static FieldRange any() { return {}; }
  static FieldRange at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false}; }
  static FieldRange above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true}; }
  static FieldRange between(double lo, double hi) { return {lo, hi, false}; }
  /// (lo, hi]
  static FieldRange above_up_to(double lo, double hi) { return {lo, hi, true}; }
};

/// One field of an options struct S: its name, where it lives, what it means and its range.
/// Each options struct has one table of these next to it (S::fields()): validation
/// (validate_fields), the Python bindings (every family's fields, types, defaults and docs)
/// and the Python API's keyword handling all read it, so a field is declared once.
template <class S>
struct OptionField {
  /// A field holding one of a few named values (an enum), read and written by name.
  struct Choice {
    std::vector<std::string> names;
    std::function<std::string(const S&)> get;
    /// Sets the value named `name`; InvalidInput naming `field` for any other name.
    std::function<void(S&, const std::string& name, const std::string& field)> set;
  };
  using Member = std::variant<double S::*, int S::*, long S::*, bool S::*, std::optional<double> S::*,
                              std::optional<bool> S::*, Choice>;

  std::string name;
  Member member;
  std::string doc;
  FieldRange range = {};
};

template <class S>
using OptionFields = std::vector<OptionField<S>>;

/// A Choice field over the enum member `member`, its values named as in `values`.
template <class S, class E>
typename OptionField<S>::Choice choice_field(E S::* member, std::vector<std::pair<std::string, E>> values) {
  typename OptionField<S>::Choice c;
  for (const auto& v : values) c.names.push_back(v.first);
  c.get = [member, values](const S& s) {
    for (const auto& v : values)
      if (s.*member == v.second) return v.first;
    return values.front().first;
  };
  c.set = [member, values](S& s, const std::string& name, const std::string& field) {
    std::string list;
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (values[k].first == name) {
        s.*member = values[k].second;
        return;
      }
      list += (k == 0 ? "'" : (k + 1 == values.size() ? " or '" : ", '")) + values[k].first + "'";
    }
    throw InvalidInput(field + " must be " + list + ", got '" + detail::printable(name) + "'" +
                       detail::did_you_mean(name, [&] {
                         std::vector<std::string> n;
                         for (const auto& v : values) n.push_back(v.first);
                         return n;
                       }()));
  };
  return c;
}

namespace detail {

[[noreturn]] inline void bad_option(const std::string& field, const std::string& rule, const std::string& got) {
  throw InvalidInput(field + " must be " + rule + ", got " + got);
}

/// A real option checked against its range (values quoted in full precision).
inline void check_real(const std::string& field, double v, const FieldRange& r) {
  if (!std::isfinite(v)) bad_option(field, "finite", num(v, 17));
  if (r.min_open ? !(v > r.min) : !(v >= r.min))
    bad_option(field, (r.min_open ? "> " : ">= ") + num(r.min, 17), num(v, 17));
  if (v > r.max) bad_option(field, "<= " + num(r.max, 17), num(v, 17));
}

/// An integer option checked against its range.
inline void check_integer(const std::string& field, long v, const FieldRange& r) {
  if (std::isfinite(r.min) && (r.min_open ? !(v > r.min) : !(v >= r.min)))
    bad_option(field, (r.min_open ? "> " : ">= ") + std::to_string(static_cast<long>(r.min)), std::to_string(v));
  if (std::isfinite(r.max) && v > r.max)
    bad_option(field, "<= " + std::to_string(static_cast<long>(r.max)), std::to_string(v));
}

}  // namespace detail

/// Check every field of `s` against its range, in the table's order; InvalidInput names
/// the first bad one as `prefix.name` (or `name` with no prefix) with its value.
template <class S>
void validate_fields(const S& s, const OptionFields<S>& fields, const std::string& prefix) {
  for (const OptionField<S>& f : fields) {
    const std::string field = prefix.empty() ? f.name : prefix + "." + f.name;
    std::visit(
        [&](const auto& member) {
          using M = std::decay_t<decltype(member)>;
          if constexpr (std::is_same_v<M, double S::*>) {
            detail::check_real(field, s.*member, f.range);
          } else if constexpr (std::is_same_v<M, int S::*> || std::is_same_v<M, long S::*>) {
            detail::check_integer(field, s.*member, f.range);
          } else if constexpr (std::is_same_v<M, std::optional<double> S::*>) {
            if (s.*member) detail::check_real(field, *(s.*member), f.range);
          }
        },
        f.member);
  }
}

}  // namespace hhpso
