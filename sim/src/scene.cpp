#include "vsonar/sim/scene.hpp"

#include <algorithm>
#include <boost/geometry/algorithms/area.hpp>
#include <boost/geometry/algorithms/covered_by.hpp>
#include <boost/geometry/core/cs.hpp>
#include <boost/geometry/geometries/register/ring.hpp>
#include <boost/mpl/int.hpp>
#include <cmath>
#include <limits>
#include <type_traits>

#include "raycast.hpp"

// Eigen::Vector2d as a Boost.Geometry point and a vector of them as an open
// ring (the last vertex is not repeated), in whichever order the user gave.
namespace boost::geometry::traits {
template <>
struct tag<Eigen::Vector2d> {
  using type = point_tag;
};
template <>
struct coordinate_type<Eigen::Vector2d> {
  using type = double;
};
template <>
struct coordinate_system<Eigen::Vector2d> {
  using type = cs::cartesian;
};
template <>
struct dimension<Eigen::Vector2d> : boost::mpl::int_<2> {};
template <std::size_t D>
struct access<Eigen::Vector2d, D> {
  static double get(const Eigen::Vector2d& p) { return p[D]; }
  static void set(Eigen::Vector2d& p, double v) { p[D] = v; }
};
}  // namespace boost::geometry::traits
BOOST_GEOMETRY_REGISTER_RING(std::vector<Eigen::Vector2d>)
namespace boost::geometry::traits {
template <>
struct closure<std::vector<Eigen::Vector2d>> {
  static const closure_selector value = open;
};
}  // namespace boost::geometry::traits

namespace vsonar::sim {

using internal::castPrepared;
using internal::kInf;
using internal::Prepared;
using internal::PreparedHit;

bool FloorRegion::contains(const Eigen::Vector2d& p) const {
  if (ring) {
    const double d2 = (p - ring->centre).squaredNorm();
    return d2 >= ring->inner_m * ring->inner_m && d2 <= ring->outer_m * ring->outer_m;
  }
  return insidePolygon(polygon, p);
}

TruthKind kindOf(const Surface& surface) {
  return surface.kind ? *surface.kind : truthKindOfType(surface.object_type);
}

bool insidePolygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  if (poly.size() < 3) return false;
  return boost::geometry::covered_by(p, poly);
}

double polygonArea(const std::vector<Eigen::Vector2d>& poly) {
  if (poly.size() < 3) return 0.0;
  return std::abs(boost::geometry::area(poly));  // signed by the vertices' order
}

Hit castRay(const Scene& scene, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  Prepared p;
  p.prepare(scene);
  const PreparedHit h = castPrepared(p, o, d);
  Hit hit;
  hit.t = h.t;
  hit.surface = p.surfaces[static_cast<std::size_t>(h.material)];
  hit.normal = h.normal;
  hit.is_floor = h.is_floor;
  return hit;
}

std::optional<double> trueRange(const Scene& scene, const Eigen::Vector3d& cam, double angle_rad,
                                const std::string& type, double max_range_m) {
  return trueRangeFrom(scene, cam, Eigen::Vector2d::Zero(), angle_rad, type, max_range_m);
}

std::optional<double> trueRangeFrom(const Scene& scene, const Eigen::Vector3d& cam,
                                    const Eigen::Vector2d& origin, double angle_rad,
                                    const std::string& type, double max_range_m) {
  const Eigen::Vector2d dir(std::cos(angle_rad), std::sin(angle_rad));
  Prepared prepared;
  prepared.prepare(scene);
  // Which surface hides floor point P(s) from the camera (nullptr: none).
  auto hider = [&](double s) -> const Surface* {
    const Eigen::Vector3d p(origin.x() + s * dir.x(), origin.y() + s * dir.y(), 0.0);
    const Eigen::Vector3d seg = p - cam;
    const double len = seg.norm();
    const PreparedHit hit = castPrepared(prepared, cam, seg / len);
    if (hit.is_floor || hit.t >= len - 1e-9) {
      // The floor point itself is reached; outside the floor's extent counts as an obstacle.
      if (hit.is_floor && hit.material == internal::kOutsideMaterial) return &scene.outside;
      return nullptr;
    }
    return prepared.surfaces[static_cast<std::size_t>(hit.material)];
  };
  // March to the first floor point that `type` hides, then bisect its start.
  auto hiddenByType = [&](double s) {
    const Surface* h = hider(s);
    return h != nullptr && h->object_type == type;
  };
  constexpr double kStep = 0.004;
  for (double s = kStep; s <= max_range_m; s += kStep) {
    if (!hiddenByType(s)) continue;
    double a = s - kStep, b = s;
    for (int it = 0; it < 40; ++it) {
      const double m = 0.5 * (a + b);
      (hiddenByType(m) ? b : a) = m;
    }
    return b;
  }
  return std::nullopt;
}

RayTruth rayTruth(const Scene& scene, const Eigen::Vector3d& cam, const Eigen::Vector2d& origin,
                  double angle_rad, double start_m, double end_m) {
  RayTruth out;
  out.angle_rad = angle_rad;
  if (!(end_m > start_m) || !std::isfinite(start_m) || !std::isfinite(end_m)) return out;
  out.in_view = true;
  out.visible_start_m = start_m;
  out.visible_end_m = end_m;
  const Eigen::Vector2d dir(std::cos(angle_rad), std::sin(angle_rad));
  Prepared prepared;
  prepared.prepare(scene);
  // What the camera sees at floor point P(s): free floor (nullptr), a flat
  // object covering it, or the solid that hides it.
  struct State {
    const Surface* surface = nullptr;
    bool solid = false;
  };
  auto state = [&](double s) -> State {
    const Eigen::Vector2d q = origin + s * dir;
    const Eigen::Vector3d seg = Eigen::Vector3d(q.x(), q.y(), 0.0) - cam;
    const double len = seg.norm();
    const PreparedHit hit = castPrepared(prepared, cam, seg / len);
    if (!hit.is_floor && hit.t < len - 1e-9)
      return {prepared.surfaces[static_cast<std::size_t>(hit.material)], true};
    const Surface* floor =
        prepared.surfaces[static_cast<std::size_t>(internal::floorMaterial(prepared, q))];
    if (floor->object_type.empty()) return {};
    return {floor, false};
  };
  auto typeOf = [](const State& st) -> const std::string* {
    return st.surface ? &st.surface->object_type : nullptr;
  };
  // The boundary in (a, b] where the predicate becomes true (false at a, true at b).
  auto bisect = [&](double a, double b, auto&& holds) {
    while (b - a > 1e-4) {
      const double m = 0.5 * (a + b);
      (holds(state(m)) ? b : a) = m;
    }
    return b;
  };
  auto record = [&](const State& st, double range, bool near_edge, bool seen) {
    TruthObject t;
    t.type = st.surface->object_type;
    t.color_class = st.surface->color_class;
    t.kind = kindOf(*st.surface);
    t.range_m = range;
    t.near_edge = near_edge;
    t.seen = seen;
    out.objects.push_back(std::move(t));
  };
  auto known = [&](const std::string& type) {
    return std::any_of(out.objects.begin(), out.objects.end(),
                       [&](const TruthObject& t) { return t.type == type; });
  };
  const State first = state(start_m);
  bool solid_seen = false;
  if (first.surface) {
    record(first, start_m, true, true);
    if (first.solid) {
      solid_seen = true;
      out.visible_end_m = start_m;
    }
  }
  double s = start_m;
  while (s < end_m) {
    const double next = std::min(end_m, s + std::max(0.004, 0.005 * s));
    const State cur = state(next);
    if (cur.solid && !solid_seen) {
      solid_seen = true;
      out.visible_end_m = bisect(s, next, [](const State& st) { return st.solid; });
    }
    const std::string* type = typeOf(cur);
    if (type && !known(*type)) {
      const double b =
          bisect(s, next, [&](const State& st) { return typeOf(st) && *typeOf(st) == *type; });
      const State before = state(std::max(start_m, b - 2e-4));
      record(cur, b, false, !(before.solid && before.surface != cur.surface));
    }
    s = next;
  }
  std::sort(out.objects.begin(), out.objects.end(),
            [](const TruthObject& a, const TruthObject& b) { return a.range_m < b.range_m; });
  return out;
}

}  // namespace vsonar::sim
