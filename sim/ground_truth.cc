#include "sim/ground_truth.h"

#include "sim/mujoco_errors.h"

namespace tb {

GroundTruth::GroundTruth(const SimWorld* world, const GripperNames& names) : world_(world) {
  gripper_root_ = mj_name2id(world->model(), mjOBJ_BODY, names.mount.c_str());
}

bool GroundTruth::IsGripperBody(int body) const {
  const mjModel* m = world_->model();
  // Walk up to the world; the gripper is the subtree under its mount.
  for (int b = body; b > 0; b = m->body_parentid[b]) {
    if (b == gripper_root_) return true;
  }
  return false;
}

std::vector<std::string> GroundTruth::Objects() const {
  const mjModel* m = world_->model();
  std::vector<std::string> out;
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_FREE) continue;
    const int b = m->jnt_bodyid[j];
    if (b == gripper_root_) continue;
    const char* name = mj_id2name(m, mjOBJ_BODY, b);
    out.emplace_back(name != nullptr ? name : "body" + std::to_string(b));
  }
  return out;
}

bool GroundTruth::HasObject(const std::string& body) const {
  for (const std::string& o : Objects()) {
    if (o == body) return true;
  }
  return false;
}

Pose GroundTruth::BodyPose(const std::string& body) const {
  const int b = world_->RequireId(mjOBJ_BODY, body);
  const mjData* d = world_->data();
  Pose X = Pose::Identity();
  X.translation() = Vec3(d->xpos[3 * static_cast<std::ptrdiff_t>(b)], d->xpos[3 * static_cast<std::ptrdiff_t>(b) + 1],
                         d->xpos[3 * static_cast<std::ptrdiff_t>(b) + 2]);
  X.linear() =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * static_cast<std::ptrdiff_t>(b));
  return X;
}

Pose GroundTruth::TcpPose() const {
  const mjData* d = world_->data();
  const int b = gripper_root_;
  Pose X = Pose::Identity();
  if (b < 0) return X;
  X.translation() = Vec3(d->xpos[3 * static_cast<std::ptrdiff_t>(b)], d->xpos[3 * static_cast<std::ptrdiff_t>(b) + 1],
                         d->xpos[3 * static_cast<std::ptrdiff_t>(b) + 2]);
  X.linear() =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * static_cast<std::ptrdiff_t>(b));
  return X;
}

int GroundTruth::GripperContacts(const std::string& body, double* normal_force) const {
  const int b = world_->RequireId(mjOBJ_BODY, body);
  const mjModel* m = world_->model();
  const mjData* d = world_->data();
  int n = 0;
  double total = 0.0;
  for (int i = 0; i < d->ncon; ++i) {
    const int b1 = m->geom_bodyid[d->contact[i].geom1];
    const int b2 = m->geom_bodyid[d->contact[i].geom2];
    const bool hit = (b1 == b && IsGripperBody(b2)) || (b2 == b && IsGripperBody(b1));
    if (!hit) continue;
    ++n;
    mjtNum f[6];
    mj_contactForce(m, d, i, f);
    total += f[0];
  }
  if (normal_force != nullptr) *normal_force = total;
  return n;
}

int GroundTruth::EnvironmentContacts(const std::string& body) const {
  const int b = world_->RequireId(mjOBJ_BODY, body);
  const mjModel* m = world_->model();
  const mjData* d = world_->data();
  int n = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const int b1 = m->geom_bodyid[d->contact[i].geom1];
    const int b2 = m->geom_bodyid[d->contact[i].geom2];
    if (b1 != b && b2 != b) continue;
    const int other = b1 == b ? b2 : b1;
    if (other != b && !IsGripperBody(other)) ++n;
  }
  return n;
}

}  // namespace tb
