#include "sim/layout_randomiser.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace tb {

LayoutRandomiser::LayoutRandomiser(SimWorld* world, std::vector<ObjectRandomisation> specs) : world_(world) {
  const mjModel* m = world->model();
  for (ObjectRandomisation& s : specs) {
    Target t;
    t.body = world->RequireId(mjOBJ_BODY, s.body);
    const int j = m->body_jntadr[t.body];
    if (j < 0 || m->jnt_type[j] != mjJNT_FREE) {
      throw std::runtime_error(world->path() + ": body '" + s.body +
                               "' has no free joint; only free objects can be randomised");
    }
    t.qpos_adr = m->jnt_qposadr[j];
    t.spec = std::move(s);
    targets_.push_back(std::move(t));
  }
  original_rgba_.assign(m->geom_rgba, m->geom_rgba + 4 * static_cast<std::ptrdiff_t>(m->ngeom));
}

bool LayoutRandomiser::Interpenetrating() const {
  const mjModel* m = world_->model();
  const mjData* d = world_->data();
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int b1 = m->body_rootid[m->geom_bodyid[c.geom1]];
    const int b2 = m->body_rootid[m->geom_bodyid[c.geom2]];
    if (b1 != 0 && b2 != 0 && b1 != b2 && c.dist < -0.001) return true;
  }
  return false;
}

void LayoutRandomiser::Apply(uint64_t seed) {
  mjModel* m = world_->mutable_model();
  mjData* d = world_->mutable_data();
  std::copy(original_rgba_.begin(), original_rgba_.end(), m->geom_rgba);
  std::vector<double> nominal(d->qpos, d->qpos + m->nq);
  SplitMix64 rng(seed);
  constexpr int kTries = 50;
  for (int attempt = 0; attempt < kTries; ++attempt) {
    std::copy(nominal.begin(), nominal.end(), d->qpos);
    for (const Target& t : targets_) {
      double* q = d->qpos + t.qpos_adr;
      q[0] += rng.uniform(-t.spec.xy.x(), t.spec.xy.x());
      q[1] += rng.uniform(-t.spec.xy.y(), t.spec.xy.y());
      const double yaw = rng.uniform(-t.spec.yaw, t.spec.yaw);
      // Rotate about world z: q_new = q_yaw * q_nominal.
      const Eigen::Quaterniond qz(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
      const Eigen::Quaterniond qn(q[3], q[4], q[5], q[6]);
      const Eigen::Quaterniond qr = (qz * qn).normalized();
      q[3] = qr.w(), q[4] = qr.x(), q[5] = qr.y(), q[6] = qr.z();
      if (t.spec.colour) {
        const double rgb[3] = {rng.uniform(t.spec.colour_lo, t.spec.colour_hi),
                               rng.uniform(t.spec.colour_lo, t.spec.colour_hi),
                               rng.uniform(t.spec.colour_lo, t.spec.colour_hi)};
        for (int g = 0; g < m->ngeom; ++g) {
          if (m->geom_bodyid[g] != t.body) continue;
          for (int c = 0; c < 3; ++c) m->geom_rgba[4 * g + c] = static_cast<float>(rgb[c]);
        }
      }
    }
    for (int i = 0; i < m->nv; ++i) d->qvel[i] = 0.0;
    // A rejected attempt may have filled the contact buffer: its warning must not outlive it.
    for (int w = 0; w < mjNWARNING; ++w) d->warning[w] = mjWarningStat{};
    mj_forward(m, d);
    if (!Interpenetrating()) return;
  }
  throw std::runtime_error(world_->path() + ": could not place the objects without overlap in " +
                           std::to_string(kTries) + " tries; reduce the randomisation ranges");
}

std::vector<ObjectRandomisation> DefaultRandomisation(const SimWorld& world, double xy, double yaw, bool colour) {
  const mjModel* m = world.model();
  std::vector<ObjectRandomisation> out;
  for (int b = 1; b < m->nbody; ++b) {
    if (m->body_parentid[b] != 0) continue;  // root bodies only
    const int j = m->body_jntadr[b];
    if (j < 0 || m->jnt_type[j] != mjJNT_FREE) continue;
    const char* name = mj_id2name(m, mjOBJ_BODY, b);
    if (name == nullptr || std::string(name).rfind("gripper", 0) == 0) continue;
    ObjectRandomisation r;
    r.body = name;
    r.xy = {xy, xy};
    r.yaw = yaw;
    r.colour = colour;
    out.push_back(r);
  }
  return out;
}

}  // namespace tb
