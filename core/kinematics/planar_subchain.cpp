#include "core/kinematics/planar_subchain.h"

#include <algorithm>
#include <cmath>

#include "core/kinematics/chain.h"

namespace dal {

std::vector<double> defaultHold(const RobotModel& full) {
  std::vector<double> q(full.dof(), 0.0);
  for (int i = 0; i < full.dof(); ++i)
    if (!full.joints[i].continuous) q[i] = std::clamp(0.0, full.joints[i].lower, full.joints[i].upper);
  return q;
}

namespace {

void checkHold(const RobotModel& full, const std::vector<double>& hold) {
  if (static_cast<int>(hold.size()) != full.dof())
    throw Error(full.id + ": " + std::to_string(hold.size()) + " held joint values for " +
                std::to_string(full.dof()) + " joints");
  for (int i = 0; i < full.dof(); ++i)
    if (!std::isfinite(hold[i])) throw Error(full.id + ": held value of " + full.joints[i].name + " is not finite");
}

bool parallel(const Vec3& a, const Vec3& b, double tol) { return a.cross(b).norm() <= tol; }

}  // namespace

PlanarCandidate planarSubchain(const RobotModel& full, const std::vector<int>& S, const std::vector<double>& hold,
                               const std::string& robot, double angle_tol) {
  checkHold(full, hold);
  if (S.size() < 2) throw Error(full.id + ": a planar sub-chain needs at least two joints");
  for (size_t k = 0; k < S.size(); ++k)
    if (S[k] < 0 || S[k] >= full.dof() || (k > 0 && S[k] <= S[k - 1]))
      throw Error(full.id + ": planar joints must be distinct joint indices in chain order");
  ChainData d;
  forwardKinematics(full, Pose::Identity(), hold.data(), d);
  const Vec3 tip = d.ee.translation();

  // Plane: z along the first axis, signed so that planar x follows the base x; y = up.
  Vec3 n = d.frames[S[0]].linear().col(2);
  Vec3 up = Vec3::UnitZ() - n.dot(Vec3::UnitZ()) * n;
  if (up.norm() < 1e-6) up = Vec3::UnitY() - n.dot(Vec3::UnitY()) * n;  // vertical axes
  up.normalize();
  if (up.cross(n).dot(Vec3::UnitX()) < 0) n = -n;
  Mat3 R;
  R.col(0) = up.cross(n);
  R.col(1) = up;
  R.col(2) = n;

  PlanarCandidate c;
  c.joints = S;
  std::vector<Vec3> centre;  // where each axis pierces the tool point's plane
  for (int j : S) {
    const Vec3 z = d.frames[j].linear().col(2), p = d.frames[j].translation();
    if (!parallel(z, n, angle_tol))
      throw Error(full.id + ": joint " + full.joints[j].name + "'s axis is not parallel to " +
                  full.joints[S[0]].name + "'s (angle " + std::to_string(std::asin(std::min(1.0, z.cross(n).norm()))) +
                  " rad)");
    c.plane_offset = std::max(c.plane_offset, std::abs(n.dot(p - tip)));
    centre.push_back(p - n.dot(p - tip) * n);
  }
  centre.push_back(tip);
  c.one_plane = c.plane_offset <= 1e-9;

  Pose plane = Pose::Identity();
  plane.linear() = R;
  plane.translation() = centre[0];

  RobotModel& m = c.model;
  std::string names;
  for (int j : S) names += (names.empty() ? "" : ", ") + full.joints[j].name;
  m.id = full.id + "_planar";
  m.name = full.name + " planar (" + names + ")";
  m.planar = true;
  m.source = "planar sub-chain of " + robot + " found by the parallel-axis finder";
  double phi_prev = 0;
  HardwareMap h;
  h.robot = robot;
  h.fixed = hold;
  for (size_t k = 0; k < S.size(); ++k) {
    const Vec3 v = R.transpose() * (centre[k + 1] - centre[k]);
    const double L = std::hypot(v.x(), v.y());
    if (L < 1e-9)
      throw Error(full.id + ": the link after joint " + full.joints[S[k]].name +
                  " has no length in the plane (its axis meets the next one)");
    const double phi = std::atan2(v.y(), v.x());
    const double s = d.frames[S[k]].linear().col(2).dot(n) > 0 ? 1.0 : -1.0;
    // theta_k = s q_k + offset_k must give the link's absolute angle phi at the held q.
    m.dh.push_back(DHRow{L, 0, 0, std::remainder(phi - phi_prev - s * hold[S[k]], 2 * M_PI), s});
    phi_prev = phi;
    m.joints.push_back(full.joints[S[k]]);
    m.link_width.push_back(0.06);
    h.joint_map.push_back(S[k]);
    h.sign.push_back(1);
    h.offset.push_back(0);
  }
  h.plane = plane;
  char buf[160];
  std::snprintf(buf, sizeof buf, c.one_plane ? "EXACT: the links move in one plane (offset %.3g m)"
                                             : "the links move in parallel planes up to %.4g m apart; the tool point is exact, "
                                               "the drawn links are projections", c.plane_offset);
  h.note = buf;
  m.hardware = h;
  validate(m, m.id);
  return c;
}

std::vector<PlanarCandidate> findPlanarSubchains(const RobotModel& full, const std::vector<double>& hold,
                                                 const std::string& robot, double angle_tol, double dist_tol) {
  checkHold(full, hold);
  ChainData d;
  forwardKinematics(full, Pose::Identity(), hold.data(), d);
  const Vec3 tip = d.ee.translation();
  std::vector<PlanarCandidate> out;
  std::vector<bool> used(full.dof(), false);
  // A joint whose axis meets the next one's in the plane (or passes through the tool point)
  // only turns the links after it in place of that one: leave it out (held).
  auto nonDegenerate = [&](std::vector<int> S) {
    if (S.empty()) return S;
    const Vec3 n = d.frames[S[0]].linear().col(2);
    auto centre = [&](int j) {
      const Vec3 p = d.frames[j].translation();
      return Vec3(p - n.dot(p - tip) * n);
    };
    Vec3 next = tip;
    std::vector<int> kept;
    for (auto it = S.rbegin(); it != S.rend(); ++it) {
      const Vec3 c = centre(*it);
      if ((c - next).norm() < 1e-9) continue;
      kept.insert(kept.begin(), *it);
      next = c;
    }
    return kept;
  };
  auto offer = [&](std::vector<int> S) {
    S = nonDegenerate(S);
    if (S.size() < 2) return;
    for (const auto& o : out)
      if (o.joints == S) return;
    try {
      out.push_back(planarSubchain(full, S, hold, robot, angle_tol));
      out.back().one_plane = out.back().plane_offset <= dist_tol;
    } catch (const Error&) {
      // a degenerate link (two axes meeting): not a planar chain
    }
  };
  for (int i = 0; i < full.dof(); ++i) {
    if (used[i]) continue;
    const Vec3 n = d.frames[i].linear().col(2);
    std::vector<int> group, inPlane;
    for (int j = i; j < full.dof(); ++j)
      if (!used[j] && parallel(d.frames[j].linear().col(2), n, angle_tol)) {
        used[j] = true;
        group.push_back(j);
        if (std::abs(n.dot(d.frames[j].translation() - tip)) <= dist_tol) inPlane.push_back(j);
      }
    offer(inPlane);
    if (inPlane.size() != group.size()) offer(group);
  }
  std::stable_sort(out.begin(), out.end(), [](const PlanarCandidate& a, const PlanarCandidate& b) {
    if (a.one_plane != b.one_plane) return a.one_plane;
    return a.joints.size() > b.joints.size();
  });
  return out;
}

}  // namespace dal
