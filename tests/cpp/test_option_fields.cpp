// The options' field tables (option_fields.hpp): every family's table describes its struct,
// its defaults pass, and every range it declares is what validate() enforces, naming the
// field: a value just outside each bound is refused, one on an open bound too.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <type_traits>

#include <gtest/gtest.h>

#include "hhpso/error.hpp"
#include "hhpso/planner_options.hpp"

using namespace hhpso;

namespace {

template <class S>
std::string error_of(const S& s) {
  try {
    s.validate();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

// Sets field f of s to v (a real or an integer field).
template <class S>
bool set_number(S& s, const OptionField<S>& f, double v) {
  return std::visit(
      [&](const auto& member) {
        using M = std::decay_t<decltype(member)>;
        if constexpr (std::is_same_v<M, double S::*>) {
          s.*member = v;
          return true;
        } else if constexpr (std::is_same_v<M, int S::*>) {
          s.*member = static_cast<int>(v);
          return true;
        } else if constexpr (std::is_same_v<M, long S::*>) {
          s.*member = static_cast<long>(v);
          return true;
        } else if constexpr (std::is_same_v<M, std::optional<double> S::*>) {
          s.*member = v;
          return true;
        } else {
          return false;
        }
      },
      f.member);
}

template <class S>
bool is_real(const OptionField<S>& f) {
  return std::holds_alternative<double S::*>(f.member) || std::holds_alternative<std::optional<double> S::*>(f.member);
}

template <class S>
void expect_table_is_enforced(const std::string& prefix) {
  SCOPED_TRACE(prefix.empty() ? "PlannerOptions" : prefix);
  EXPECT_EQ(error_of(S{}), "");
  std::set<std::string> names;
  for (const OptionField<S>& f : S::fields()) {
    EXPECT_TRUE(names.insert(f.name).second) << f.name;
    EXPECT_FALSE(f.doc.empty()) << f.name;
    const std::string field = (prefix.empty() ? "" : prefix + ".") + f.name + " must be ";
    const double step = is_real(f) ? 1e-6 : 1.0;
    if (std::isfinite(f.range.min)) {
      S s;
      ASSERT_TRUE(set_number(s, f, f.range.min_open ? f.range.min : f.range.min - step)) << f.name;
      EXPECT_EQ(error_of(s).rfind(field, 0), 0u) << error_of(s);
      S ok;
      set_number(ok, f, f.range.min_open ? f.range.min + step : f.range.min);
      EXPECT_EQ(error_of(ok).find(f.name + " "), std::string::npos) << error_of(ok);
    }
    if (std::isfinite(f.range.max)) {
      S s;
      ASSERT_TRUE(set_number(s, f, f.range.max + step)) << f.name;
      EXPECT_EQ(error_of(s).rfind(field, 0), 0u) << error_of(s);
    }
    if (is_real(f)) {
      S s;
      set_number(s, f, std::nan(""));
      EXPECT_EQ(error_of(s), field + "finite, got nan");
    }
  }
}

}  // namespace

TEST(OptionFields, EveryTableIsWhatValidationEnforces) {
  expect_table_is_enforced<PlannerOptions>("");
  expect_table_is_enforced<ConstraintMargins>("margins");
  expect_table_is_enforced<RefineOptions>("refine");
  expect_table_is_enforced<ResolutionOptions>("resolution");
  expect_table_is_enforced<PsoOptions>("pso");
  // Every algorithm of the registry's list (optimizers/algorithms.hpp).
#define CHECK_TABLE(Class, name, description) expect_table_is_enforced<Class::Options>(#name);
  HHPSO_OPTIMIZERS(CHECK_TABLE)
#undef CHECK_TABLE
}

TEST(OptionFields, AChoiceIsReadAndWrittenByName) {
  const auto& fields = PsoOptions::fields();
  const auto it =
      std::find_if(fields.begin(), fields.end(), [](const auto& f) { return f.name == "init_lateral_band"; });
  ASSERT_NE(it, fields.end());
  const auto& c = std::get<OptionField<PsoOptions>::Choice>(it->member);
  PsoOptions o;
  EXPECT_EQ(c.get(o), "clamp");
  c.set(o, "truncate", "pso.init_lateral_band");
  EXPECT_EQ(o.init_lateral_band, LateralBand::Truncate);
  try {
    c.set(o, "truncat", "pso.init_lateral_band");
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_STREQ(e.what(),
                 "pso.init_lateral_band must be 'clamp' or 'truncate', got 'truncat' (did you mean "
                 "\"truncate\"?)");
  }
}
