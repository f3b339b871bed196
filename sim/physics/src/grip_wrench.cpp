// The grip's wrench space (grip_wrench.hpp): a few small LPs, solved by GLPK.
//
// GLPK (libglpk-dev) rather than CLP: a plain C API of a few calls, one small shared library,
// exact statuses for infeasible and unbounded problems, and problems here are tiny (tens of
// columns, a dozen rows) so CLP's speed on large problems buys nothing. Its environment is
// thread-local (Debian builds it with TLS), so campaign threads each solve their own.
#include "gripsim/physics/grip_wrench.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <vector>

#include <Eigen/Geometry>
#include <glpk.h>

#include "gripsim/units.hpp"

namespace gripsim::physics {
namespace {

// A load moves the object into a finger when its motion there has more than sin 5 deg of it
// against the finger's push (WrenchJoint::ratchet): a motion along the pad's face does not
// backdrive the finger.
constexpr double kPushedIntoCos = 0.0871557427;

struct ProbDeleter {
  void operator()(glp_prob* p) const { glp_delete_prob(p); }
};

// A unit vector perpendicular to n, along `prefer` (its part across n) when it is not along n.
Eigen::Vector3d perpendicular(const Eigen::Vector3d& n, const Eigen::Vector3d& prefer) {
  Eigen::Vector3d t = prefer - prefer.dot(n) * n;
  if (t.norm() < 1e-6) {
    const Eigen::Vector3d other = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    t = other - other.dot(n) * n;
  }
  return t.normalized();
}

// The joint rows, proximal F1..F3 then distal F1..F3, added for the joints some contact loads,
// their bounds from the drives; the rows' indices (0: none).
std::array<int, 6> addJointRows(glp_prob* P, const GripWrenchInput& in, const Eigen::Vector3d& force,
                                const Eigen::Vector3d& torque) {
  std::array<int, 6> joint_row{};
  for (const auto& c : in.contacts) {
    if (c.finger < 0 || c.finger > 2) continue;
    if (c.segment == FingerSegment::Proximal || c.segment == FingerSegment::Distal) joint_row[c.finger] = -1;
    if (c.segment == FingerSegment::Distal) joint_row[3 + c.finger] = -1;
  }
  // Whether the load moves the object into finger f (its ratchets then hold): the object's
  // motion under the load at each of the finger's contacts (the load's direction, or the
  // rotation's velocity about the centre of mass) against the contact's normal, their mean.
  auto pushedInto = [&](int f) {
    double sum = 0;
    int count = 0;
    for (const auto& c : in.contacts) {
      if (c.finger != f) continue;
      Eigen::Vector3d v = force;
      if (torque.norm() > 0) v = torque.cross(c.point_m - in.com_m);
      if (v.norm() < 1e-12) continue;
      sum += v.normalized().dot(c.normal.normalized());
      ++count;
    }
    return count > 0 && sum / count < -kPushedIntoCos;
  };
  for (int j = 0; j < 6; ++j) {
    if (joint_row[j] == 0) continue;
    const WrenchJoint& jt = j < 3 ? in.proximal[j] : in.distal[j - 3];
    joint_row[j] = glp_add_rows(P, 1);
    // The drive's closing torque is minus the row (the contacts' torque on the finger):
    // the row lies in [-most, -least].
    const double hold_nmm = std::max(0.0, jt.hold_nm) * kMToMm;
    const double tol = std::max(1.0, jt.push_tolerance);
    double least_nmm = -hold_nmm, most_nmm = hold_nmm;
    if (!std::isnan(jt.push_nm)) {
      least_nmm = jt.push_nm * kMToMm / tol;
      most_nmm = jt.ratchet && !pushedInto(j % 3) ? jt.push_nm * kMToMm * tol
                                                   : std::max(hold_nmm, jt.push_nm * kMToMm * tol);
    }
    if (jt.at_closing_stop) least_nmm = -std::numeric_limits<double>::infinity();
    const double lb = -most_nmm, ub = -least_nmm;
    if (!std::isfinite(lb))
      glp_set_row_bnds(P, joint_row[j], std::isfinite(ub) ? GLP_UP : GLP_FR, 0, ub);
    else if (!std::isfinite(ub))
      glp_set_row_bnds(P, joint_row[j], GLP_LO, lb, 0);
    else if (ub > lb)
      glp_set_row_bnds(P, joint_row[j], GLP_DB, lb, ub);
    else
      glp_set_row_bnds(P, joint_row[j], GLP_FX, lb, lb);
  }
  return joint_row;
}

// A contact's friction law at a unit normal force, as generators: the force each puts on the
// object and its torsional moment about the normal (N mm). Without torsion, `facets` on the
// cone's rim. With it, the engines' soft-pad law (MuJoCo's condim 4: (f_t / mu)^2 +
// (tau / torsion)^2 <= f_n^2; Bullet's separate bound |tau| <= torsion f_n contains it) by an
// inscribed polytope of that ellipsoid: the rim, two rings at +-45 deg of latitude and the two
// poles, conservative by a few per cent between its points as the faceted cone is. The rim and
// the poles alone (a bipyramid, a third of the LP's time) fall short by up to 1 - 1/sqrt(2),
// 29 %, where both frictions are at their limit; against the validation ramps (results/fidelity/)
// they gave Spearman 0.796 in Bullet and 0.793 in MuJoCo where these rings give 0.795 and 0.801.
// The torsion matters where the grip's contacts lie near one line: the weight's moment about
// that line has nothing else to resist it.
struct Generator {
  Eigen::Vector3d force, moment_nmm;
};
std::vector<Generator> contactGenerators(const Eigen::Vector3d& n, const Eigen::Vector3d& t1,
                                         const Eigen::Vector3d& t2, double mu, double torsion_nmm, int facets) {
  std::vector<Generator> out;
  auto ring = [&](double tangent, double twist) {
    for (int j = 0; j < facets; ++j) {
      const double phi = 2 * kPi * j / facets;
      out.push_back({n + tangent * (std::cos(phi) * t1 + std::sin(phi) * t2), twist * n});
    }
  };
  ring(mu, 0);
  if (torsion_nmm > 0) {
    const double c = std::sqrt(0.5);
    ring(c * mu, c * torsion_nmm);
    ring(c * mu, -c * torsion_nmm);
    out.push_back({n, torsion_nmm * n});
    out.push_back({n, -torsion_nmm * n});
  }
  return out;
}

// Columns: each contact's generators (their weight is a share of its normal force, N).
void addContactColumns(glp_prob* P, const GripWrenchInput& in, const Eigen::Vector3d& pz, int facets,
                       const std::array<int, 6>& joint_row) {
  std::vector<int> ind(1);  // GLPK's arrays are 1-based
  std::vector<double> val(1);
  for (const auto& c : in.contacts) {
    const Eigen::Vector3d n = c.normal.normalized();
    const Eigen::Vector3d t1 = perpendicular(n, pz), t2 = n.cross(t1);
    const Eigen::Vector3d r_mm = (c.point_m - in.com_m) * kMToMm;
    for (const Generator& gen : contactGenerators(n, t1, t2, in.mu, in.torsion_m * kMToMm, facets)) {
      const Eigen::Vector3d& g = gen.force;
      const Eigen::Vector3d m = r_mm.cross(g) + gen.moment_nmm;
      ind.resize(1);
      val.resize(1);
      for (int k = 0; k < 3; ++k) {
        ind.push_back(1 + k), val.push_back(g[k]);
        ind.push_back(4 + k), val.push_back(m[k]);
      }
      auto jointLoad = [&](int row, const WrenchJoint& jt) {
        if (row <= 0) return;
        // The finger takes -g at the contact and the torsion's -moment: their torque about
        // the joint's axis.
        const Eigen::Vector3d arm_mm = (c.point_m - jt.origin_m) * kMToMm;
        ind.push_back(row), val.push_back((arm_mm.cross(-g) - gen.moment_nmm).dot(jt.axis.normalized()));
      };
      if (c.finger >= 0 && c.finger <= 2 && c.segment != FingerSegment::Other) {
        jointLoad(joint_row[c.finger], in.proximal[c.finger]);
        if (c.segment == FingerSegment::Distal) jointLoad(joint_row[3 + c.finger], in.distal[c.finger]);
      }
      // Rounding's residues (cos(pi / 2) = 6e-17) as exact zeros: GLPK's primal simplex was
      // seen to stop at a wrong optimum (s = 0) over such a near-degenerate matrix.
      for (std::size_t e = 1; e < val.size(); ++e)
        if (std::abs(val[e]) < 1e-12) val[e] = 0;
      const int col = glp_add_cols(P, 1);
      glp_set_col_bnds(P, col, GLP_LO, 0, 0);
      glp_set_mat_col(P, col, int(ind.size()) - 1, ind.data(), val.data());
    }
  }
}

// The load's column: its multiple s, the objective.
void addLoadColumn(glp_prob* P, const Eigen::Vector3d& force, const Eigen::Vector3d& torque) {
  const int s_col = glp_add_cols(P, 1);
  glp_set_col_bnds(P, s_col, GLP_LO, 0, 0);
  glp_set_obj_coef(P, s_col, 1);
  int sind[7];
  double sval[7];
  for (int a = 0; a < 3; ++a) {
    sind[1 + a] = 1 + a, sval[1 + a] = std::abs(force[a]) < 1e-12 ? 0.0 : force[a];
    sind[4 + a] = 4 + a, sval[4 + a] = std::abs(torque[a]) < 1e-12 ? 0.0 : torque[a];
  }
  glp_set_mat_col(P, s_col, 6, sind, sval);
}

// The LP of one load: the largest multiple s of (force, torque) the contacts balance with the
// weight, within their cones and the drives' joint loads. A fresh problem per load: re-solving
// one problem with the load's column changed in place (warm or from an advanced basis) was seen
// to stop at a wrong optimum after an unbounded solve; these LPs take microseconds to build.
std::unique_ptr<glp_prob, ProbDeleter> buildLp(const GripWrenchInput& in, const Eigen::Vector3d& pz, int facets,
                                               const Eigen::Vector3d& force, const Eigen::Vector3d& torque) {
  std::unique_ptr<glp_prob, ProbDeleter> lp(glp_create_prob());
  glp_prob* P = lp.get();
  glp_set_obj_dir(P, GLP_MAX);

  // Rows 1-3 force balance (N), 4-6 torque balance about the centre of mass (N mm).
  glp_add_rows(P, 6);
  const Eigen::Vector3d weight = in.mass_kg * in.gravity_mps2;
  for (int k = 0; k < 3; ++k) {
    glp_set_row_bnds(P, 1 + k, GLP_FX, -weight[k], -weight[k]);
    glp_set_row_bnds(P, 4 + k, GLP_FX, 0, 0);
  }
  const std::array<int, 6> joint_row = addJointRows(P, in, force, torque);
  addContactColumns(P, in, pz, facets, joint_row);
  addLoadColumn(P, force, torque);
  return lp;
}

// Each LP by the primal simplex from an advanced basis and, unless that found a positive
// optimum, again by the dual then primal simplex from the standard one: GLPK's simplex was seen
// to report an optimum at s = 0 on a near-degenerate problem that the other start solved. Every
// optimum it reports is a feasible load, so the larger of the two is kept (and an unbounded
// answer from either). Solving every LP both ways, as before, gave the same figures within a
// relative 1e-5 over the 462 Bullet trials of scenes/campaigns/engines.yaml, and identical ones
// over the validation ramps' LPs, at twice the time.
// NaN when neither solved it (*infeasible, or the reason in notes); infinity when unbounded.
double solveLp(const GripWrenchInput& in, const Eigen::Vector3d& pz, int facets, const Eigen::Vector3d& force,
               const Eigen::Vector3d& torque, bool* infeasible, bool* unbounded, std::ostringstream& notes) {
  double best = kNaN;
  int status = 0, rc = 0;
  for (int attempt = 0; attempt < 2 && !(best > 0); ++attempt) {
    auto lp = buildLp(in, pz, facets, force, torque);
    glp_prob* P = lp.get();
    glp_scale_prob(P, GLP_SF_AUTO);
    glp_smcp parm;
    glp_init_smcp(&parm);
    parm.msg_lev = GLP_MSG_OFF;
    parm.it_lim = in.iteration_limit;
    if (attempt == 0) {
      glp_adv_basis(P, 0);
      parm.meth = GLP_PRIMAL;
    } else {
      glp_std_basis(P);
      parm.meth = GLP_DUALP;
    }
    rc = glp_simplex(P, &parm);
    if (rc != 0) continue;
    status = glp_get_status(P);
    if (status == GLP_UNBND) {
      *unbounded = true;
      return std::numeric_limits<double>::infinity();
    }
    if (status == GLP_OPT) best = std::isnan(best) ? glp_get_obj_val(P) : std::max(best, glp_get_obj_val(P));
  }
  if (!std::isnan(best)) return best;
  if (status == GLP_NOFEAS) *infeasible = true;
  else if (rc == GLP_EITLIM) notes << "GLPK simplex stopped at its iteration limit " << in.iteration_limit << "; ";
  else if (rc != 0) notes << "GLPK simplex error " << rc << "; ";
  else notes << "GLPK status " << status << "; ";
  return kNaN;
}

}  // namespace

GripWrench gripWrench(const GripWrenchInput& in) {
  GripWrench out;
  const int dirs = std::max(1, in.directions);
  out.direction_force_n.assign(static_cast<std::size_t>(dirs), kNaN);
  if (in.contacts.empty()) {
    out.note = "no contacts";
    return out;
  }
  if (!(std::isfinite(in.mu) && in.mu >= 0 && std::isfinite(in.mass_kg) && in.mass_kg >= 0)) {
    out.note = "mu or mass not finite";
    return out;
  }
  const Eigen::Vector3d px = in.plane_x.normalized(), py = in.plane_y.normalized();
  const Eigen::Vector3d pz = px.cross(py).normalized();
  const int facets = std::max(3, in.cone_facets);

  glp_term_out(GLP_OFF);
  std::ostringstream notes;
  bool infeasible = false, unbounded = false;
  // One LP per load.
  auto solve = [&](const Eigen::Vector3d& force, const Eigen::Vector3d& torque) {
    return solveLp(in, pz, facets, force, torque, &infeasible, &unbounded, notes);
  };
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  for (int k = 0; k < dirs; ++k) {
    const double a = 2 * kPi * k / dirs;
    const double v = solve(std::cos(a) * px + std::sin(a) * py, zero);
    out.direction_force_n[static_cast<std::size_t>(k)] = v;
    if (!std::isnan(v) && (out.weakest_direction < 0 || v < out.force_n)) {
      out.force_n = v;
      out.weakest_direction = k;
    }
  }
  for (int sense = 0; sense < 2; ++sense) {
    const double v = solve(zero, sense == 0 ? pz : Eigen::Vector3d(-pz));
    out.torque_sense_nmm[static_cast<std::size_t>(sense)] = v;
    if (!std::isnan(v)) out.torque_nmm = std::isnan(out.torque_nmm) ? v : std::min(out.torque_nmm, v);
  }
  if (infeasible) notes << "the contacts cannot balance the object's weight; ";
  if (std::isinf(out.force_n) || std::isinf(out.torque_nmm)) notes << "unbounded (a contact on a rigid link); ";
  else if (unbounded) notes << "some directions unbounded; ";
  if (std::isinf(out.force_n)) out.force_n = kNaN;
  if (std::isinf(out.torque_nmm)) out.torque_nmm = kNaN;
  // A partial answer is no answer: a direction whose LP failed makes the smallest unknown.
  for (double v : out.direction_force_n)
    if (std::isnan(v)) out.force_n = kNaN;
  for (double v : out.torque_sense_nmm)
    if (std::isnan(v)) out.torque_nmm = kNaN;
  // Every problem is deleted: the thread's GLPK environment goes too (a campaign's threads
  // end without GLPK's help, and a leak checker would report it).
  glp_free_env();
  out.note = notes.str();
  if (out.note.size() >= 2) out.note.resize(out.note.size() - 2);
  return out;
}

}  // namespace gripsim::physics
