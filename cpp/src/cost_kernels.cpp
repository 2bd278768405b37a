// The cost model's hot path (CostModel, hhpso/cost.hpp): the kernel that evaluates one path
// or a batch of paths, built once per instruction set (hhpso/isa.hpp) and chosen at run time.
// Allocation-free; the batch equals the single evaluation to the last bit.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "cost_grid.hpp"
#include "cost_terms.hpp"
#include "hhpso/cost.hpp"
#include "hhpso/error.hpp"
#include "hhpso/isa.hpp"

namespace hhpso {
namespace {

using detail::BroadPhaseGrid;

/// Slope of a segment with (almost) no horizontal extent: Δz divided by this floor, which
/// keeps it finite, steep, and of the sign of Δz (docs/model.md, eq. 17).
constexpr double kMinHorizontal = 1e-6;
constexpr double kInf = std::numeric_limits<double>::infinity();
/// Paths evaluated together by the batch kernel (its per-path sums live on the stack).
constexpr int kLanes = 16;

// The turning angle atan2(c, d) for c >= 0 (so in [0, π]), branch-free so that the batch
// loops vectorize: Cephes' arctangent (S. L. Moshier; also Go's math.Atan), which reduces
// t = c / |d| to |x| <= 0.66 (x = t, (t − 1)/(t + 1) or −1/t, each as one division of c and
// |d|) and uses atan x = x + x·z·P(z)/Q(z), z = x². Within a few ulp of std::atan2
// (tests/cpp/test_cost.cpp); several times cheaper than libm's correctly rounded atan2.
constexpr double kAtanP0 = -8.750608600031904122785e-01, kAtanP1 = -1.615753718733365076637e+01,
                 kAtanP2 = -7.500855792314704667340e+01, kAtanP3 = -1.228866684490136173410e+02,
                 kAtanP4 = -6.485021904942025371773e+01;
constexpr double kAtanQ0 = 2.485846490142306297962e+01, kAtanQ1 = 1.650270098316988542046e+02,
                 kAtanQ2 = 4.328810604912902668951e+02, kAtanQ3 = 4.853903996359136964868e+02,
                 kAtanQ4 = 1.945506571482613964425e+02;
constexpr double kTan3Pi8 = 2.41421356237309504880;        // tan(3π/8)
constexpr double kMoreBits = 6.123233995736765886130e-17;  // π/2 − double(π/2)
constexpr double kPi = 3.14159265358979323846, kPi2 = 1.57079632679489661923, kPi4 = 0.78539816339744830962;

inline double turn_angle(double c, double d) {
  const double ad = std::abs(d);
  const bool small = c <= 0.66 * ad;                  // t <= 0.66: atan t
  const bool big = c > kTan3Pi8 * ad;                 // t > tan(3π/8): π/2 + atan(−1/t)
  const double num = small ? c : big ? -ad : c - ad;  // else π/4 + atan((t − 1)/(t + 1))
  const double den = small ? ad : big ? c : c + ad;
  // c = d = 0 (only by underflow: both legs have length) gives 0, as atan2(0, 0) does.
  const double x = num / (den == 0.0 ? 1.0 : den);
  const double z = x * x;
  const double r = z * ((((kAtanP0 * z + kAtanP1) * z + kAtanP2) * z + kAtanP3) * z + kAtanP4) /
                   (((((z + kAtanQ0) * z + kAtanQ1) * z + kAtanQ2) * z + kAtanQ3) * z + kAtanQ4);
  const double offset = small ? 0.0 : big ? kPi2 : kPi4;
  const double more = small ? 0.0 : big ? kMoreBits : 0.5 * kMoreBits;
  const double a = offset + (x * r + x + more);
  return d < 0.0 ? kPi - a : a;
}

// Radar and missile terms and the zone count of one interior waypoint in cell `c` (cell_of).
template <bool kLinearRadar>
HHPSO_ALWAYS_INLINE inline void add_hazards(const Scenario& scenario, const BroadPhaseGrid& grid, int c, double x,
                                            double y, double z, double& radar, double& missile, int& in_zones) {
  if (c < 0) return;
  const BroadPhaseGrid::Cell& cell = grid.cells[c];
  const RadarModel& model = scenario.radar_model;
  const BroadPhaseGrid::SiteChunk* chunks = grid.chunks.data();
  const int sites_end = z > cell.sites_top ? cell.radars : cell.sites_end;  // above the domes: none
  const int missiles = std::min(cell.missiles, sites_end);
  // A site out of range adds exactly +0.0 (no change; so do the unused slots), so the loops
  // need no branch on the range test (taken or not at random): a chunk's four terms are
  // computed as one vector, then added in order, which gives the sums of the in-range sites
  // alone, in index order.
  double term[BroadPhaseGrid::kChunk];
  if constexpr (kLinearRadar) {  // ζ1 = 1
    for (int k = cell.radars; k < missiles; ++k) {
      const BroadPhaseGrid::SiteChunk& s = chunks[k];
      for (int j = 0; j < BroadPhaseGrid::kChunk; ++j) {
        const double sx = x - s.x[j], sy = y - s.y[j], sz = z - s.z[j];
        const double d2 = sx * sx + sy * sy + sz * sz;
        const double t = 1.0 / (1.0 + model.zeta2 * (d2 * d2 / model.sigma));
        term[j] = d2 > s.range2[j] ? 0.0 : t;
      }
      for (int j = 0; j < BroadPhaseGrid::kChunk; ++j) radar += term[j];
    }
  } else {
    for (int k = cell.radars; k < missiles; ++k) {
      const BroadPhaseGrid::SiteChunk& s = chunks[k];
      for (int j = 0; j < BroadPhaseGrid::kChunk; ++j) {
        const double sx = x - s.x[j], sy = y - s.y[j], sz = z - s.z[j];
        const double d2 = sx * sx + sy * sy + sz * sz;
        if (d2 > s.range2[j]) continue;
        radar += 1.0 / (1.0 + model.zeta2 * std::pow(d2 * d2 / model.sigma, model.zeta1));
      }
    }
  }
  for (int k = missiles; k < sites_end; ++k) {
    const BroadPhaseGrid::SiteChunk& s = chunks[k];
    for (int j = 0; j < BroadPhaseGrid::kChunk; ++j) {
      const double sx = x - s.x[j], sy = y - s.y[j], sz = z - s.z[j];
      const double d2 = sx * sx + sy * sy + sz * sz;
      const double r4 = s.range2[j] * s.range2[j];
      const double t = r4 / (r4 + d2 * d2);
      term[j] = d2 > s.range2[j] ? 0.0 : t;
    }
    for (int j = 0; j < BroadPhaseGrid::kChunk; ++j) missile += term[j];
  }
  if (!(z < cell.cover_z_min) && !(z > cell.cover_z_max)) {  // NoFlyZone::contains' band test
    ++in_zones;
    return;
  }
  // Every listed zone, each without a branch (which zone holds a point, and how many, is a
  // coin toss along a path): the point counts once if any holds it.
  bool inside_any = false;
  for (int k = cell.zones; k < cell.zones_end; ++k) {
    const BroadPhaseGrid::CellZone& zc = grid.zone_items[k];
    if (zc.whole) {
      inside_any |= scenario.no_fly_zones[zc.zone].contains(Vector3(x, y, z));
      continue;
    }
    const double dx = x - zc.cx, dy = y - zc.cy;
    bool inside = !(z < zc.z_min) & !(z > zc.z_max) & !(x < zc.x_lo) & !(x > zc.x_hi) & !(y < zc.y_lo) &
                  !(y > zc.y_hi) & (dx * dx + dy * dy <= zc.r2);
    for (int e = 0; e < BroadPhaseGrid::kCellEdges; ++e)
      inside &= !(zc.ex[e] * (y - zc.vy[e]) - zc.ey[e] * (x - zc.vx[e]) < 0);
    inside_any |= inside;
  }
  in_zones += inside_any;
}

// The kernel behind both evaluate()s: `lanes` <= kLanes paths at w (layout of
// CostModel::evaluate_batch). kOnePath fixes stride and lanes to 1 for the single evaluation;
// kLinearRadar is the radar model's ζ1 == 1.
template <bool kOnePath, bool kLinearRadar>
HHPSO_ALWAYS_INLINE inline void evaluate_lanes(const Scenario& scenario, const BroadPhaseGrid& grid, const double* w,
                                               int n, int stride_arg, int lanes_arg, int readable_arg,
                                               Evaluation* out) {
  const int stride = kOnePath ? 1 : stride_arg;
  const int lanes = kOnePath ? 1 : lanes_arg;
  // The loops that vectorize run over whole vectors where the layout has the room (`readable`
  // lanes from w): a lane beyond `lanes` is computed and dropped, which is cheaper than the
  // scalar remainder loop the compiler would add (with a branch per turn).
  const int vlanes = kOnePath ? 1
                              : std::min(readable_arg, (lanes_arg + CostModel::kBatchBlock - 1) /
                                                           CostModel::kBatchBlock * CostModel::kBatchBlock);
  const Terrain& terrain = scenario.terrain;
  const VehicleLimits& limits = scenario.limits;
  const double c0 = limits.climb[0], c1 = limits.climb[1], c2 = limits.climb[2];
  const double l0 = limits.glide[0], l1 = limits.glide[1], l2 = limits.glide[2];
  // Coordinate c of waypoint i of path p.
  auto at = [&](int i, int c) { return w + (3 * i + c) * stride; };

  // Segments 0..n-2: length, climb/glide slopes, and the turn at each segment's start, the
  // paths innermost (contiguous: these loops vectorize). In groups of 4 paths (one AVX2
  // vector), all the segments of a group before the next group: a group's running sums stay
  // in registers, where a pass over all paths per segment stores and reloads them each time.
  constexpr int kGroup = kOnePath ? 1 : 4;
  double length[kLanes], g1[kLanes], g2[kLanes], turn_sum[kLanes], turn_max[kLanes];
  for (int p0 = 0; p0 < vlanes; p0 += kGroup) {
    double len[kGroup], gc[kGroup], gg[kGroup], ts[kGroup], tm[kGroup], pdx[kGroup], pdy[kGroup], ph[kGroup];
    for (int p = 0; p < kGroup; ++p) {
      len[p] = 0.0, gc[p] = -kInf, gg[p] = -kInf, ts[p] = 0.0, tm[p] = 0.0;
      pdx[p] = 0.0, pdy[p] = 0.0, ph[p] = 0.0;
    }
    for (int i = 0; i + 1 < n; ++i) {
      const double *ax = at(i, 0) + p0, *ay = at(i, 1) + p0, *az = at(i, 2) + p0;
      const double *bx = at(i + 1, 0) + p0, *by = at(i + 1, 1) + p0, *bz = at(i + 1, 2) + p0;
      for (int p = 0; p < kGroup; ++p) {
        const double dx = bx[p] - ax[p], dy = by[p] - ay[p], dz = bz[p] - az[p], z = az[p];
        const double h2 = dx * dx + dy * dy;
        const double h = std::sqrt(h2);
        len[p] += std::sqrt(h2 + dz * dz);
        const double slope = dz / std::max(h, kMinHorizontal);
        // α(z) and β(z) of eq. 15–16 (VehicleLimits::max_climb, min_glide).
        gc[p] = std::max(gc[p], slope - ((c0 * z + c1) * z + c2));
        gg[p] = std::max(gg[p], ((l0 * z + l1) * z + l2) - slope);
        // Horizontal turning angle at waypoint i (eq. 12), 0 at i = 0 (no previous leg) and
        // for a zero-length leg: arccos(a·b / |a||b|) as atan2(|a×b|, a·b), the same angle
        // without arccos's cancellation near 0 and π (a straight path gives exactly 0).
        // (Computed for every leg and then selected: no branch, so the loop vectorizes.)
        const double angle = turn_angle(std::abs(pdx[p] * dy - pdy[p] * dx), pdx[p] * dx + pdy[p] * dy);
        const double theta = (ph[p] > 0.0) & (h > 0.0) ? angle : 0.0;
        ts[p] += theta;
        tm[p] = std::max(tm[p], theta);
        pdx[p] = dx, pdy[p] = dy, ph[p] = h;
      }
    }
    for (int p = 0; p < kGroup; ++p)
      length[p0 + p] = len[p], g1[p0 + p] = gc[p], g2[p0 + p] = gg[p], turn_sum[p0 + p] = ts[p],
                  turn_max[p0 + p] = tm[p];
  }

  // Interior waypoints 1..n-2, a block of them at a time. First across the paths (these loops
  // vectorize): altitude (a terrain lookup per point) and the point's broad-phase cell. Then
  // threats and zones, scalar, one path after the other: consecutive waypoints of a path lie
  // in the same or neighbouring cells, so the branches on a cell's contents are predicted
  // better than when taking the paths in turn at each waypoint, which jumps between cells.
  // A block holds a whole path of up to 65 waypoints (the paper's 35 and most sized ones):
  // blocks of 8 cost a mispredicted loop exit per block and path (measured: 7 % more
  // mispredictions and 2.5 % more instructions about the start–goal line).
  constexpr int kBlock = 64;
  double altitude[kLanes], radar[kLanes], missile[kLanes], min_clearance[kLanes];
  int in_zones[kLanes];
  int cell[kBlock][kLanes];
  for (int p = 0; p < vlanes; ++p) altitude[p] = 0.0, min_clearance[p] = kInf;
  for (int p = 0; p < lanes; ++p) radar[p] = 0.0, missile[p] = 0.0, in_zones[p] = 0;
  if constexpr (kOnePath) {  // the same, without the blocks' bookkeeping
    for (int i = 1; i + 1 < n; ++i) {
      const double x = at(i, 0)[0], y = at(i, 1)[0], z = at(i, 2)[0];
      const double clearance = z - terrain.height(x, y);
      altitude[0] += std::max(0.0, clearance);
      min_clearance[0] = std::min(min_clearance[0], clearance);
      add_hazards<kLinearRadar>(scenario, grid, grid.cell_of(x, y), x, y, z, radar[0], missile[0], in_zones[0]);
    }
  }
  for (int i0 = 1; !kOnePath && i0 + 1 < n; i0 += kBlock) {
    const int i1 = std::min(n - 1, i0 + kBlock);
    for (int i = i0; i < i1; ++i) {
      const double *x = at(i, 0), *y = at(i, 1), *z = at(i, 2);
      int* cells = cell[i - i0];
      double height[kLanes];
      terrain.heights(x, y, vlanes, height);
      for (int p = 0; p < vlanes; ++p) {
        const double clearance = z[p] - height[p];
        altitude[p] += std::max(0.0, clearance);
        min_clearance[p] = std::min(min_clearance[p], clearance);
        cells[p] = grid.cell_of_branchless(x[p], y[p]);
      }
    }
    for (int p = 0; p < lanes; ++p) {
      double r = radar[p], m = missile[p];
      int zones = in_zones[p];
      const double* q = at(i0, 0) + p;  // waypoint i of path p: q[0], q[stride], q[2 * stride]
      for (int i = i0; i < i1; ++i, q += 3 * stride)
        add_hazards<kLinearRadar>(scenario, grid, cell[i - i0][p], q[0], q[stride], q[2 * stride], r, m, zones);
      radar[p] = r, missile[p] = m, in_zones[p] = zones;
    }
  }

  const int interior = std::max(0, n - 2);
  for (int p = 0; p < lanes; ++p) {
    const double sx = at(0, 0)[p], sy = at(0, 1)[p], sz = at(0, 2)[p];
    const double tx = at(n - 1, 0)[p], ty = at(n - 1, 1)[p], tz = at(n - 1, 2)[p];
    const double direct = std::sqrt((tx - sx) * (tx - sx) + (ty - sy) * (ty - sy) + (tz - sz) * (tz - sz));
    // No interior waypoint: the altitude condition falls back to the end points.
    if (n <= 2) min_clearance[p] = std::min(sz - terrain.height(sx, sy), tz - terrain.height(tx, ty));
    Evaluation& e = out[p];
    e.f1_length = direct > 0.0 ? length[p] / direct : length[p];
    e.f2_altitude = altitude[p] / n;
    e.f3_radar = radar[p];
    e.f4_missile = missile[p];
    e.f5_smoothness = interior > 0 ? turn_sum[p] / interior : 0.0;
    e.g1_climb = g1[p];
    e.g2_glide = g2[p];
    e.g3_turn = turn_max[p] - limits.theta_max;
    e.g4_altitude = limits.terrain_clearance() - min_clearance[p];
    e.h1_nfz = in_zones[p];
    detail::combine_terms(scenario, e);
    e.strict_success = false;
    e.first_segment_in_nfz = -1;
    e.min_polyline_clearance = std::numeric_limits<double>::quiet_NaN();  // not checked here
  }
}

}  // namespace

void CostModel::evaluate(const double* w, int n, Evaluation& e) const {
  // One path is a batch of one: with stride 1 the structure of arrays is the n × 3 array.
  if (scenario_.radar_model.zeta1 == 1.0) evaluate_lanes<true, true>(scenario_, *grid_, w, n, 1, 1, 1, &e);
  else evaluate_lanes<true, false>(scenario_, *grid_, w, n, 1, 1, 1, &e);
}

// The batch kernel once per instruction set: the same source inlined into functions built for
// each target, so the loops over the paths vectorize 2 or 4 wide (AVX-512's 8 measured no
// faster than AVX2 here). Same operations in the same order, none fused: the same bits from
// each (tests/cpp/test_problem.cpp compares them).
struct CostModel::Kernels {
  HHPSO_ALWAYS_INLINE static void run(const CostModel& m, const double* soa, int n, int stride, int count,
                                      Evaluation* out) {
    // ζ1 = 1 (the paper's radar, and the default) as a constant: the kernel then has no pow
    // branch, and the compiler keeps more of it in registers (6 % fewer instructions).
    const bool linear_radar = m.scenario_.radar_model.zeta1 == 1.0;
    for (int p0 = 0; p0 < count; p0 += kLanes) {
      const int lanes = std::min(kLanes, count - p0);
      if (linear_radar)
        evaluate_lanes<false, true>(m.scenario_, *m.grid_, soa + p0, n, stride, lanes, stride - p0, out + p0);
      else evaluate_lanes<false, false>(m.scenario_, *m.grid_, soa + p0, n, stride, lanes, stride - p0, out + p0);
    }
  }
  static void baseline(const CostModel& m, const double* soa, int n, int stride, int count, Evaluation* out) {
    run(m, soa, n, stride, count, out);
  }
#if defined(HHPSO_X86_DISPATCH)
  __attribute__((target("avx2"))) static void avx2(const CostModel& m, const double* soa, int n, int stride, int count,
                                                   Evaluation* out) {
    run(m, soa, n, stride, count, out);
  }
#endif
};

void CostModel::evaluate_batch(const double* soa, int n, int stride, int count, Evaluation* out) const {
  if (count < 0 || stride < count)
    throw InvalidInput("evaluate_batch needs 0 <= count <= stride, got count " + std::to_string(count) + ", stride " +
                       std::to_string(stride));
#if defined(HHPSO_X86_DISPATCH)
  switch (active_isa()) {
    case Isa::Avx2: return Kernels::avx2(*this, soa, n, stride, count, out);
    case Isa::Baseline: break;
  }
#endif
  Kernels::baseline(*this, soa, n, stride, count, out);
}

}  // namespace hhpso
