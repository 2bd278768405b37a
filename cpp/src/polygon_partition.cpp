#include "hhpso/polygon_partition.hpp"

#include <algorithm>
#include <map>
#include <string>
#include <utility>

#include "hhpso/detail/format.hpp"
#include "hhpso/error.hpp"

namespace hhpso {
namespace {

using Point = Eigen::Vector2d;
using detail::num;

double cross(const Point& o, const Point& a, const Point& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}
int orientation(const Point& o, const Point& a, const Point& b) {
  const double c = cross(o, a, b);
  return (c > 0) - (c < 0);
}
/// p lies on the closed segment a-b, given that the three are collinear.
bool within(const Point& a, const Point& b, const Point& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= p.y() &&
         p.y() <= std::max(a.y(), b.y());
}
/// The closed segments a-b and c-d share a point.
bool segments_meet(const Point& a, const Point& b, const Point& c, const Point& d) {
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d), o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  if (o1 == 0 && within(a, b, c)) return true;
  if (o2 == 0 && within(a, b, d)) return true;
  if (o3 == 0 && within(c, d, a)) return true;
  if (o4 == 0 && within(c, d, b)) return true;
  return false;
}
/// p in the closed triangle a, b, c (counter-clockwise).
bool in_triangle(const Point& p, const Point& a, const Point& b, const Point& c) {
  return cross(a, b, p) >= 0 && cross(b, c, p) >= 0 && cross(c, a, p) >= 0;
}

Point row(const Eigen::MatrixX2d& v, Eigen::Index i) { return v.row(i).transpose(); }

Eigen::MatrixX2d gather(const Eigen::MatrixX2d& v, const std::vector<int>& idx) {
  Eigen::MatrixX2d out(static_cast<Eigen::Index>(idx.size()), 2);
  for (std::size_t i = 0; i < idx.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = v.row(idx[i]);
  return out;
}

/// Ear clipping of a simple counter-clockwise polygon: the triangles (vertex indices) and the
/// diagonals cut on the way.
void triangulate(const Eigen::MatrixX2d& v, std::vector<std::vector<int>>& triangles,
                 std::vector<std::pair<int, int>>& diagonals) {
  std::vector<int> ring(static_cast<std::size_t>(v.rows()));
  for (std::size_t i = 0; i < ring.size(); ++i) ring[i] = static_cast<int>(i);
  std::size_t at = 0;
  while (ring.size() > 3) {
    const std::size_t n = ring.size();
    bool clipped = false;
    for (std::size_t step = 0; step < n && !clipped; ++step) {
      const std::size_t i = (at + step) % n;
      const int a = ring[(i + n - 1) % n], b = ring[i], c = ring[(i + 1) % n];
      if (!(cross(row(v, a), row(v, b), row(v, c)) > 0)) continue;  // reflex or straight: no ear
      bool empty = true;
      for (const int p : ring)
        if (p != a && p != b && p != c && in_triangle(row(v, p), row(v, a), row(v, b), row(v, c))) {
          empty = false;
          break;
        }
      if (!empty) continue;
      triangles.push_back({a, b, c});
      diagonals.emplace_back(a, c);
      ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
      at = i % ring.size();
      clipped = true;
    }
    if (clipped) continue;
    // No ear: only straight vertices are left to go. Dropping one leaves the region as it is
    // (its neighbours' edge passes through it).
    bool dropped = false;
    for (std::size_t i = 0; i < n && !dropped; ++i) {
      const int a = ring[(i + n - 1) % n], b = ring[i], c = ring[(i + 1) % n];
      if (cross(row(v, a), row(v, b), row(v, c)) == 0) {
        ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
        dropped = true;
      }
    }
    if (!dropped) throw InvalidInput("no-fly zone polygon could not be split into convex pieces (degenerate outline)");
  }
  if (cross(row(v, ring[0]), row(v, ring[1]), row(v, ring[2])) > 0) triangles.push_back(ring);
}

}  // namespace

Eigen::MatrixX2d simple_polygon_ccw(const Eigen::MatrixX2d& vertices) {
  const Eigen::Index k = vertices.rows();
  double area2 = 0;
  for (Eigen::Index i = 0; i < k; ++i) {
    const Point a = row(vertices, i), b = row(vertices, (i + 1) % k);
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  Eigen::MatrixX2d ccw = area2 < 0 ? Eigen::MatrixX2d(vertices.colwise().reverse()) : vertices;
  auto edge = [&](Eigen::Index i) {
    return "edge " + std::to_string(i) + " (vertices " + std::to_string(i) + "-" + std::to_string((i + 1) % k) + ")";
  };
  for (Eigen::Index i = 0; i < k; ++i) {
    const Point a = row(ccw, i), b = row(ccw, (i + 1) % k), c = row(ccw, (i + 2) % k);
    // A spike: the next edge runs back along this one.
    if (orientation(a, b, c) == 0 && (b - a).dot(c - b) < 0)
      throw InvalidInput("no-fly zone polygon is not simple: it doubles back at vertex " +
                         std::to_string(area2 < 0 ? k - 1 - (i + 1) % k : (i + 1) % k) + " (" + num(b.x()) + ", " +
                         num(b.y()) + ")");
    for (Eigen::Index j = i + 2; j < k; ++j) {
      if (i == 0 && j == k - 1) continue;  // neighbours through the closing vertex
      if (segments_meet(a, b, row(ccw, j), row(ccw, (j + 1) % k))) {
        // Name the edges in the caller's order.
        const Eigen::Index ei = area2 < 0 ? (2 * k - 2 - i) % k : i, ej = area2 < 0 ? (2 * k - 2 - j) % k : j;
        throw InvalidInput("no-fly zone polygon is self-intersecting: " + edge(std::min(ei, ej)) + " meets " +
                           edge(std::max(ei, ej)));
      }
    }
  }
  return ccw;
}

bool is_convex_ccw(const Eigen::MatrixX2d& ccw) {
  const Eigen::Index k = ccw.rows();
  for (Eigen::Index i = 0; i < k; ++i)
    if (cross(row(ccw, i), row(ccw, (i + 1) % k), row(ccw, (i + 2) % k)) < 0) return false;
  return true;
}

std::vector<Eigen::MatrixX2d> convex_partition(const Eigen::MatrixX2d& ccw) {
  if (is_convex_ccw(ccw)) return {ccw};
  std::vector<std::vector<int>> pieces;
  std::vector<std::pair<int, int>> diagonals;
  triangulate(ccw, pieces, diagonals);
  // Hertel–Mehlhorn: owner[{a, b}] is the piece holding the directed edge a -> b.
  std::map<std::pair<int, int>, int> owner;
  auto claim = [&](int p) {
    const auto& ring = pieces[static_cast<std::size_t>(p)];
    for (std::size_t i = 0; i < ring.size(); ++i) owner[{ring[i], ring[(i + 1) % ring.size()]}] = p;
  };
  for (int p = 0; p < static_cast<int>(pieces.size()); ++p) claim(p);
  std::vector<bool> alive(pieces.size(), true);
  for (const auto& [a, c] : diagonals) {
    // The diagonal a - c separates the piece with c -> a from the one with a -> c.
    const auto pa = owner.find({c, a}), pc = owner.find({a, c});
    if (pa == owner.end() || pc == owner.end() || pa->second == pc->second) continue;
    const auto& p = pieces[static_cast<std::size_t>(pa->second)];
    const auto& q = pieces[static_cast<std::size_t>(pc->second)];
    // Merged ring: p from a round to c, then q's vertices strictly between c and a.
    auto rotate_to = [](const std::vector<int>& ring, int first) {
      std::vector<int> out(ring);
      std::rotate(out.begin(), std::find(out.begin(), out.end(), first), out.end());
      return out;
    };
    std::vector<int> merged = rotate_to(p, a);          // a, ..., c (p holds c -> a, so c is last)
    const std::vector<int> q_from_c = rotate_to(q, c);  // c, ..., a
    merged.insert(merged.end(), q_from_c.begin() + 1, q_from_c.end() - 1);
    const std::size_t m = merged.size();
    auto convex_at = [&](std::size_t i) {
      return cross(row(ccw, merged[(i + m - 1) % m]), row(ccw, merged[i]), row(ccw, merged[(i + 1) % m])) >= 0;
    };
    const std::size_t ia = 0, ic = p.size() - 1;
    if (!convex_at(ia) || !convex_at(ic)) continue;
    const int into = pa->second, from = pc->second;
    owner.erase({c, a});
    owner.erase({a, c});
    pieces[static_cast<std::size_t>(into)] = merged;
    alive[static_cast<std::size_t>(from)] = false;
    claim(into);
  }
  std::vector<Eigen::MatrixX2d> out;
  for (std::size_t p = 0; p < pieces.size(); ++p)
    if (alive[p]) out.push_back(gather(ccw, pieces[p]));
  return out;
}

}  // namespace hhpso
