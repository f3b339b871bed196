// Barrett configurations (thesis 2.3; docs/design.md §Configurations): fix the thumb line through
// the thumb's contact; mirroring the second finger's contact across it puts it on the first
// finger's line, which fixes the spread and the palm centre. The thumb line's direction is
// searched in one dimension for the best force line criterion C1.
#include "gripsim/configuration.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <sstream>

#include "gripsim/criteria.hpp"
#include "gripsim/error.hpp"

namespace gripsim {

ParamProblem ConfigurationParams::validate() const {
  std::ostringstream e;
  if (!(max_spread_rad > 0) || max_spread_rad > hand.spread_max_rad) {
    e << "must be in (0, " << hand.spread_max_rad << "] rad, got " << max_spread_rad;
    return {"max_spread_rad", e.str()};
  }
  if (search_samples < 3 || search_samples > 100000) {
    e << "must be in [3, 100000], got " << search_samples;
    return {"search_samples", e.str()};
  }
  if (search_refinements < 0 || search_refinements > 200) {
    e << "must be in [0, 200], got " << search_refinements;
    return {"search_refinements", e.str()};
  }
  return {};
}

namespace {

// Palm axes from the thumb's push direction: +y points against it (the thumb sits at +y).
struct PalmAxes {
  Vec2 x, y;
};
PalmAxes palmAxes(const Vec2& thumb_push) {
  const Vec2 y = -thumb_push;
  return {Vec2(y.y(), -y.x()), y};
}

// The hand's limits, computed once per batch: the reach range (a search over the proximal
// range) and the cosine of the largest spread (so that the search needs no atan2 for it).
struct Reach {
  double knuckle_offset_mm, min_mm, max_mm, cos_max_spread;
  explicit Reach(const ConfigurationParams& p)
      : knuckle_offset_mm(p.hand.knuckle_offset_mm), min_mm(p.hand.minReach()),
        max_mm(p.hand.maxReach()), cos_max_spread(std::cos(p.max_spread_rad)) {}
};

// Checks reach and pulling for a finger pushing along d from base point `base` (world).
Infeasible checkFinger(const Reach& reach, const Vec2& base, const Vec2& d, const Vec2& contact,
                       const Vec2& normal) {
  if (d.dot(normal) <= 0) return Infeasible::ContactBehind;
  const Vec2 knuckle = base - reach.knuckle_offset_mm * d;
  const double r = (knuckle - contact).dot(d);  // outward from the knuckle
  if (r > reach.max_mm || r < reach.min_mm) return Infeasible::OutOfReach;
  return Infeasible::None;
}

void fillDerived(Configuration* c) {
  for (int f = 0; f < 3; ++f) {
    c->extension_mm[f] = (c->contacts_mm[f] - c->palm.centre_mm).norm();
    c->deviation_rad[f] = angleBetween(c->forces[f], c->normals[f]);
  }
}

Infeasible solveTwoFinger(const Grasp& g, const ConfigurationParams& params, const Reach& reach,
                          Configuration* out) {
  const BarrettGeometry& hand = params.hand;
  // Fingers push along the grasp's common axis w towards the thumb (thesis 2.4): the axis
  // between the two regions' normals, the one the grasp was built on.
  const Vec2 w = (g.normals[0] - g.normals[2]).normalized();
  const Vec2 mid = 0.5 * (g.contacts_mm[0] + g.contacts_mm[1]);
  const PalmAxes axes = palmAxes(-w);
  Configuration c;
  c.grasp_id = g.id;
  c.two_finger = true;
  c.thumb = 2;
  const int first = (g.contacts_mm[0] - mid).dot(axes.x) < 0 ? 0 : 1;  // F1 sits at x < 0
  const std::array<int, 3> order = {first, 1 - first, 2};
  for (int f = 0; f < 3; ++f) {
    c.regions[f] = g.regions[order[f]];
    c.contacts_mm[f] = g.contacts_mm[order[f]];
    c.normals[f] = g.normals[order[f]];
  }
  c.forces = {axes.y, axes.y, -axes.y};
  c.spread_rad = 0;
  // The palm centre slides along the thumb line: place it where the extensions are most even
  // (C3), by golden section on the unimodal spread of extensions.
  const Vec2 thumb_line_point = c.contacts_mm[2];
  auto evenness = [&](double u) {
    const Vec2 o = thumb_line_point + u * axes.y;
    std::array<double, 3> e;
    for (int f = 0; f < 3; ++f) e[f] = (c.contacts_mm[f] - o).norm();
    return (e[0] - e[1]) * (e[0] - e[1]) + (e[1] - e[2]) * (e[1] - e[2]) + (e[2] - e[0]) * (e[2] - e[0]);
  };
  double lo = (mid - thumb_line_point).dot(axes.y) - hand.maxReach() - hand.knuckle_offset_mm;
  double hi = (c.contacts_mm[2] - thumb_line_point).dot(axes.y);
  const double gr = 0.5 * (std::sqrt(5.0) - 1);
  for (int it = 0; it < 60; ++it) {
    const double a = hi - gr * (hi - lo), b = lo + gr * (hi - lo);
    if (evenness(a) < evenness(b)) hi = b; else lo = a;
  }
  c.palm.centre_mm = thumb_line_point + 0.5 * (lo + hi) * axes.y;
  c.palm.yaw_rad = std::atan2(axes.x.y(), axes.x.x());
  for (int f = 0; f < 3; ++f) {
    const FingerLine line = fingerLine(hand, f, 0.0);
    const Infeasible why = checkFinger(reach, c.palm.toWorld(line.base_mm), c.palm.dirToWorld(line.push),
                                       c.contacts_mm[f], c.normals[f]);
    if (why != Infeasible::None) return why;
  }
  c.real_focus_mm = (c.contacts_mm[0] + c.contacts_mm[1] + c.contacts_mm[2]) / 3.0;
  fillDerived(&c);
  *out = c;
  return Infeasible::None;
}

// With full = false only what the thumb-direction search needs is filled in (regions,
// contacts, normals, forces, deviations); the pose, extensions and real focus are left out.
Infeasible solve(const Grasp& g, int thumb, const Vec2& thumb_push, const ConfigurationParams& params,
                 const Reach& reach, Configuration* out, bool full = true) {
  if (g.two_finger) return solveTwoFinger(g, params, reach, out);
  GRIPSIM_DEMAND(thumb >= 0 && thumb < 3);
  const BarrettGeometry& hand = params.hand;
  const double offset = hand.spread_axis_offset_mm;
  const Vec2 p3 = g.contacts_mm[thumb];
  const PalmAxes axes = palmAxes(thumb_push);
  const int ia = (thumb + 1) % 3, ib = (thumb + 2) % 3;
  const double sa = (g.contacts_mm[ia] - p3).dot(axes.x), sb = (g.contacts_mm[ib] - p3).dot(axes.x);
  int i1, i2;  // grasp contacts taken by F1 (x < 0) and F2 (x > 0)
  if (sa < 0 && sb > 0) i1 = ia, i2 = ib;
  else if (sb < 0 && sa > 0) i1 = ib, i2 = ia;
  else return Infeasible::SameSide;
  const Vec2 p1 = g.contacts_mm[i1], p2 = g.contacts_mm[i2];
  const Vec2 p2_mirror = reflectAcrossLine(p2, p3, axes.y);

  // F1's line: through its contact and the mirrored F2 contact; along the inward normal when
  // the two coincide (a grasp symmetric about the thumb line).
  Vec2 l = p2_mirror - p1;
  l = l.norm() < params.coincide_mm ? g.normals[i1] : Vec2(l.normalized());
  if (l.dot(axes.x) < 0) l = -l;  // F1 pushes towards the thumb line
  const double lx = l.dot(axes.x), ly = l.dot(axes.y);
  if (lx < 1e-12) return Infeasible::Parallel;
  if (ly < reach.cos_max_spread) return Infeasible::SpreadTooWide;  // spread = atan2(lx, ly)

  // Everything below in world coordinates from the palm axes: sin(spread) = lx, cos = ly.
  const double s1 = (p1 - p3).dot(axes.x);
  const Vec2 spread_axis = p1 + ((-offset - s1) / lx) * l;
  Configuration& c = *out;
  c.grasp_id = g.id;
  c.two_finger = false;
  c.thumb = thumb;
  c.palm.centre_mm = spread_axis + offset * axes.x;
  const std::array<int, 3> order = {i1, i2, thumb};
  for (int f = 0; f < 3; ++f) {
    c.regions[f] = g.regions[order[f]];
    c.contacts_mm[f] = g.contacts_mm[order[f]];
    c.normals[f] = g.normals[order[f]];
  }
  c.forces = {l, -lx * axes.x + ly * axes.y, -axes.y};
  const std::array<Vec2, 3> bases = {spread_axis, c.palm.centre_mm + offset * axes.x, c.palm.centre_mm};
  for (int f = 0; f < 3; ++f) {
    const Infeasible why = checkFinger(reach, bases[f], c.forces[f], c.contacts_mm[f], c.normals[f]);
    if (why != Infeasible::None) return why;
  }
  if (!full) {
    for (int f = 0; f < 3; ++f) c.deviation_rad[f] = angleBetween(c.forces[f], c.normals[f]);
    return Infeasible::None;
  }
  c.spread_rad = std::atan2(lx, ly);
  c.palm.yaw_rad = std::atan2(axes.x.y(), axes.x.x());
  // The three force lines meet on the thumb line, offset cot(spread) beside the palm centre.
  c.real_focus_mm = c.palm.centre_mm + offset * (ly / lx) * axes.y;
  fillDerived(&c);
  return Infeasible::None;
}

}  // namespace

Infeasible solveConfiguration(const Grasp& g, int thumb, const Vec2& thumb_push,
                              const ConfigurationParams& params, Configuration* out) {
  Configuration c;
  const Infeasible why = solve(g, thumb, thumb_push, params, Reach(params), &c);
  if (why == Infeasible::None) *out = c;
  return why;
}

std::vector<Configuration> generateConfigurations(const std::vector<Grasp>& grasps,
                                                  const ConfigurationParams& params, double mu,
                                                  ConfigurationCounts* counts) {
  GRIPSIM_DEMAND(params.validate().empty());
  ConfigurationCounts local;
  ConfigurationCounts& k = counts ? *counts : local;
  k = ConfigurationCounts{};
  auto tally = [&](Infeasible why) {
    switch (why) {
      case Infeasible::SpreadTooWide: ++k.spread_too_wide; break;
      case Infeasible::ContactBehind: ++k.contact_behind; break;
      case Infeasible::OutOfReach: ++k.out_of_reach; break;
      case Infeasible::SameSide: ++k.same_side; break;
      case Infeasible::Parallel: ++k.parallel; break;
      case Infeasible::None: break;
    }
  };
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Reach reach(params);
  std::vector<Configuration> out;
  for (const Grasp& g : grasps) {
    if (g.two_finger) {
      ++k.attempted;
      Configuration c;
      const Infeasible why = solve(g, 2, Vec2(0, 0), params, reach, &c);
      if (why == Infeasible::None) out.push_back(c), ++k.produced;
      else tally(why);
      continue;
    }
    for (int thumb = 0; thumb < 3; ++thumb) {
      ++k.attempted;
      // The thumb's direction, as an angle from its contact's inward normal, in (-90, 90) deg.
      const double base = std::atan2(g.normals[thumb].y(), g.normals[thumb].x());
      std::map<Infeasible, int> reasons;
      auto cost = [&](double phi, Configuration* c, bool count) {
        const Infeasible why = solve(g, thumb, unitFromAngle(base + phi), params, reach, c, false);
        if (why != Infeasible::None) {
          if (count) ++reasons[why];
          return kInf;
        }
        return forceLineC1(c->deviation_rad, mu);
      };
      const int n = params.search_samples;
      const double step = kPi / n;
      double best_phi = 0, best = kInf;
      Configuration c;
      for (int i = 0; i < n; ++i) {
        const double phi = -kPi / 2 + (i + 0.5) * step;
        const double v = cost(phi, &c, true);
        if (v < best) best = v, best_phi = phi;
      }
      if (best == kInf) {
        // Report the commonest reason this thumb placement failed.
        auto worst = std::max_element(reasons.begin(), reasons.end(),
                                      [](const auto& a, const auto& b) { return a.second < b.second; });
        tally(worst->first);
        continue;
      }
      // Golden-section refinement inside the best coarse sample's bracket.
      const double gr = 0.5 * (std::sqrt(5.0) - 1);
      double lo = best_phi - step, hi = best_phi + step;
      double a = hi - gr * (hi - lo), b = lo + gr * (hi - lo);
      double fa = cost(a, &c, false), fb = cost(b, &c, false);
      for (int it = 0; it < params.search_refinements; ++it) {
        if (fa < fb) {
          hi = b, b = a, fb = fa;
          a = hi - gr * (hi - lo), fa = cost(a, &c, false);
        } else {
          lo = a, a = b, fa = fb;
          b = lo + gr * (hi - lo), fb = cost(b, &c, false);
        }
      }
      if (std::min(fa, fb) < best) best_phi = fa < fb ? a : b;
      solve(g, thumb, unitFromAngle(base + best_phi), params, reach, &c);
      out.push_back(c);
      ++k.produced;
    }
  }
  return out;
}

}  // namespace gripsim
