#include <gtest/gtest.h>

#include "hhpso/error.hpp"
#include "hhpso/isa.hpp"

using namespace hhpso;

TEST(Isa, NamesRoundTripAndBadNamesAreRefused) {
  for (Isa isa : {Isa::Baseline, Isa::Avx2}) EXPECT_EQ(parse_isa(isa_name(isa)), isa);
  try {
    parse_isa("sse9");
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("'sse9'"), std::string::npos) << e.what();
  }
}

TEST(Isa, ActiveLevelCanBeLoweredButNotRaisedPastTheCpu) {
  const Isa before = active_isa();
  EXPECT_LE(static_cast<int>(active_isa()), static_cast<int>(best_isa()));
  set_active_isa(Isa::Baseline);
  EXPECT_EQ(active_isa(), Isa::Baseline);
  set_active_isa(best_isa());
  EXPECT_EQ(active_isa(), best_isa());
  if (best_isa() == Isa::Baseline) EXPECT_THROW(set_active_isa(Isa::Avx2), InvalidInput);
  set_active_isa(before);
}
