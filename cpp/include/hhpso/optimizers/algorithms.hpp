#pragma once
// The registry's list: every algorithm with an options family of its own, one line each.
// PlannerOptions gets one member per line (its options, named as the algorithm), the
// registry (registry.cpp) one entry, the Python bindings the options class, its field
// table and the keyword of pyhhpso.plan. The PSO variants share one family (pso) and are
// written out in registry.cpp. Adding an algorithm: docs/layout-and-development.md.

#include "hhpso/optimizers/cipde.hpp"
#include "hhpso/optimizers/cipso.hpp"
#include "hhpso/optimizers/ga.hpp"
#include "hhpso/optimizers/jade.hpp"
#include "hhpso/optimizers/mwps.hpp"
#include "hhpso/optimizers/pso.hpp"

/// X(Class, name, description): the optimizer class (with Class::Options, the one
/// constructor shape (problem, options, context) and Class::Options::fields()), the name
/// the CLI, Python and PlannerOptions::algorithm use (also the PlannerOptions member and the
/// prefix of its fields in messages, "ga.mutation"), and one line for --help and the docs.
#define HHPSO_OPTIMIZERS(X)                                        \
  X(Ga, ga, "genetic algorithm [10]")                              \
  X(Cipso, cipso, "comprehensively improved PSO [18]")             \
  X(Jade, jade, "adaptive DE with optional external archive [12]") \
  X(Cipde, cipde, "DE powered by collective information [13]")     \
  X(Mwps, mwps, "modified wolf pack search [17]")
