#include "core/model/robot_model.h"

#include <cmath>

namespace dal {

RobotModel RobotModel::planarChain(const std::vector<double>& lengths) {
  RobotModel m;
  m.id = "planar";
  // Built with append: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string here.
  m.name = "planar ";
  m.name += std::to_string(lengths.size());
  m.name += 'R';
  m.planar = true;
  for (size_t i = 0; i < lengths.size(); ++i) {
    m.dh.push_back(DHRow{lengths[i], 0, 0, 0, 1});
    JointSpec j;
    j.name = std::to_string(i + 1);
    j.name.insert(0, 1, 'q');
    m.joints.push_back(j);
    m.link_width.push_back(0.04);
  }
  return m;
}

Vec3 RobotModel::linkOffset(int i) const {
  if (!link.empty()) return link[i].translation();
  const DHRow& r = dh[i];
  return Vec3(r.a, 0, r.d);  // |Tz(d) Tx(a)| = hypot(a, d)
}

double RobotModel::reach() const {
  double r = mount.translation().norm() + tool.translation().norm();
  for (int i = 0; i < dof(); ++i) r += linkOffset(i).norm();
  return r;
}

void validate(const RobotModel& m, const std::string& where) {
  if (m.dh.empty()) throw Error(where + ": the chain has no joints");
  if (m.dof() > kMaxArmDof)
    throw Error(where + ": " + std::to_string(m.dof()) + " joints, at most " +
                std::to_string(kMaxArmDof) + " are supported");
  if (m.joints.size() != m.dh.size())
    throw Error(where + ": " + std::to_string(m.joints.size()) + " joint specs for " +
                std::to_string(m.dh.size()) + " DH rows");
  for (int i = 0; i < m.dof(); ++i) {
    const DHRow& r = m.dh[i];
    const std::string w = where + ".joints[" + std::to_string(i) + "]";
    for (double v : {r.a, r.alpha, r.d, r.theta_offset, r.sign})
      if (!std::isfinite(v)) throw Error(w + ": DH parameter is not finite");
    if (r.sign != 1.0 && r.sign != -1.0) throw Error(w + ": sign must be +1 or -1");
    if (m.planar && !(r.a > 0)) throw Error(w + ".length must be > 0");
    const JointSpec& j = m.joints[i];
    if (std::isnan(j.lower) || std::isnan(j.upper)) throw Error(w + ": limit is NaN");
    if (!j.continuous && j.lower > j.upper)
      throw Error(w + ": lower limit " + std::to_string(j.lower) + " > upper limit " +
                  std::to_string(j.upper));
    if (!(j.velocity > 0)) throw Error(w + ".velocity must be > 0");
    // A trajectory names its columns by joint: a name twice would drive one joint from two.
    for (int k = 0; k < i; ++k)
      if (!j.name.empty() && m.joints[k].name == j.name)
        throw Error(w + ": joint name '" + j.name + "' is also joints[" + std::to_string(k) + "]'s");
  }
  if (!m.link.empty()) {
    if (m.link.size() != m.dh.size())
      throw Error(where + ": " + std::to_string(m.link.size()) + " link transforms for " +
                  std::to_string(m.dh.size()) + " joints");
    if (m.planar) throw Error(where + ": a planar model has DH rows, not link transforms");
    for (size_t i = 0; i < m.link.size(); ++i) {
      const std::string w = where + ".joints[" + std::to_string(i) + "]";
      if (!m.link[i].matrix().allFinite()) throw Error(w + ": link transform is not finite");
      const DHRow& r = m.dh[i];
      if (r.a != 0 || r.alpha != 0 || r.d != 0)
        throw Error(w + ": a joint with a link transform has no DH a, alpha or d");
    }
  }
  for (const Visual& v : m.visuals)
    if (v.body < 0 || v.body > m.dof() || !v.pose.matrix().allFinite() || !v.size.allFinite())
      throw Error(where + ": a visual is attached to no body or is not finite");
  if (!m.mount.matrix().allFinite() || !m.tool.matrix().allFinite())
    throw Error(where + ": mount or tool transform is not finite");
}

}  // namespace dal
