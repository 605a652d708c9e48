#include "sim/sim_tactile_fingertips.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>

#include "sim/mujoco_errors.h"

namespace tb {
namespace {

constexpr const char* kTipName[2] = {"left", "right"};

std::string TipWhere(int k) { return std::string("SimTactileFingertips ") + kTipName[k] + " tip"; }

Eigen::Matrix3d SiteRotation(const mjData* d, int site) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat +
                                                                        9 * static_cast<std::ptrdiff_t>(site));
}

}  // namespace

SimTactileOptions MakeSimTactileOptions(const std::string& preset, std::uint64_t seed, const std::string& where) {
  SimTactileOptions o;
  for (int k = 0; k < 2; ++k) {
    o.tip[k] = tactile::MakePresetConfig(preset, where);
    o.tip[k].noise.noise_seed = seed + static_cast<std::uint64_t>(k);
    o.tip[k].noise.part_seed = seed + static_cast<std::uint64_t>(k);
  }
  return o;
}

SimTactileFingertips::SimTactileFingertips(SimWorld* world, SimTactileOptions options, GripperNames names)
    : FingertipSensor("sim_tactile_fingertips"), world_(world), options_(options), names_(std::move(names)) {
  if (world_ == nullptr) throw std::runtime_error("SimTactileFingertips: world must not be null");
  // Fail at construction, naming the tip, rather than at the first configure.
  for (int k = 0; k < 2; ++k) tactile::ValidateOrThrow(options_.tip[k], TipWhere(k));
}

SimTactileFingertips::~SimTactileFingertips() {
  if (controller_id_ >= 0) world_->RemoveController(controller_id_);
}

std::vector<TipInfo> SimTactileFingertips::tips() const {
  std::vector<TipInfo> out;
  for (int k = 0; k < 2; ++k) {
    const double rate =
        models_[k] ? models_[k]->config().dynamics.sample_rate_hz : options_.tip[k].dynamics.sample_rate_hz;
    out.push_back(TipInfo{kTipName[k], "counts", rate});
  }
  return out;
}

const tactile::TipSensorModel& SimTactileFingertips::model(int tip) const {
  if (tip < 0 || tip > 1 || !models_[tip]) {
    throw std::out_of_range("SimTactileFingertips::model: tip " + std::to_string(tip) +
                            " does not exist or the device is not configured");
  }
  return *models_[tip];
}

const std::vector<tactile::PadContact>& SimTactileFingertips::last_contacts(int tip) const {
  if (tip < 0 || tip > 1) throw std::out_of_range("SimTactileFingertips::last_contacts: tip 0 or 1");
  return contacts_[tip];
}

Status SimTactileFingertips::OnConfigure() {
  try {
    const mjModel* m = world_->model();
    const std::array<const std::string*, 2> pads{&names_.pad_left, &names_.pad_right};
    const std::array<const std::string*, 2> fingers{&names_.finger_left, &names_.finger_right};
    for (int k = 0; k < 2; ++k) {
      pad_geom_[k] = world_->RequireId(mjOBJ_GEOM, *pads[k]);
      pad_site_[k] = world_->RequireId(mjOBJ_SITE, *pads[k]);
      finger_geom_[k] = world_->RequireId(mjOBJ_GEOM, *fingers[k]);
      tactile::TactileModelConfig c = options_.tip[k];
      if (options_.geometry_from_model) {
        const int n = mj_name2id(m, mjOBJ_SITE, (*pads[k] + "_n").c_str());
        if (n >= 0) {
          const Eigen::Map<const Eigen::Vector3d> pn(m->site_pos + 3 * static_cast<std::ptrdiff_t>(n)),
              pc(m->site_pos + 3 * static_cast<std::ptrdiff_t>(pad_site_[k]));
          c.mechanics.support_radius_m = std::max(1e-4, (pn - pc).norm());
        }
        // Half-diagonal of the pad face (the two largest half-sizes of a box pad) plus a margin.
        const mjtNum* pad_size = m->geom_size + 3 * static_cast<std::ptrdiff_t>(pad_geom_[k]);
        std::array<double, 3> s{pad_size[0], pad_size[1], pad_size[2]};
        std::sort(s.begin(), s.end());
        const double reach = std::hypot(s[1], s[2]) + 0.002;
        c.mechanics.max_contact_offset_m = std::max(c.mechanics.max_contact_offset_m, reach);
      }
      models_[k] = std::make_unique<tactile::TipSensorModel>(c, world_->time());
      contacts_[k].clear();
    }
  } catch (const std::exception& e) {  // MujocoError (missing names) or a bad derived configuration
    return {StatusCode::kInvalidArgument, e.what()};
  }
  return Status::Ok();
}

Status SimTactileFingertips::OnActivate() {
  // After a fault the old controller is still registered (Error skips OnDeactivate): replace it.
  if (controller_id_ >= 0) world_->RemoveController(controller_id_);
  for (auto& model : models_) model->Reset(world_->time());
  update_count_ = 0;
  UpdateModels();
  controller_id_ = world_->AddController([this](const mjModel*, mjData*) { UpdateModels(); });
  return Status::Ok();
}

Status SimTactileFingertips::OnDeactivate() {
  if (controller_id_ >= 0) world_->RemoveController(controller_id_);
  controller_id_ = -1;
  return Status::Ok();
}

void SimTactileFingertips::UpdateModels() {
  const mjModel* m = world_->model();
  const mjData* d = world_->data();
  for (int k = 0; k < 2; ++k) contacts_[k].clear();
  outer_ = {0.0, 0.0};
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    if (c.efc_address < 0) continue;  // excluded (in the margin gap): no force
    for (int k = 0; k < 2; ++k) {
      const bool pad_is_1 = c.geom1 == pad_geom_[k];
      const bool on_pad = pad_is_1 || c.geom2 == pad_geom_[k];
      const bool on_finger = c.geom1 == finger_geom_[k] || c.geom2 == finger_geom_[k];
      if (!on_pad && !on_finger) continue;
      mjtNum f_c[6];
      mj_contactForce(m, d, i, f_c);
      if (on_finger) {
        outer_[k] += std::max(0.0, f_c[0]);
        continue;
      }
      // The contact frame's rows are (normal from geom1 to geom2, tangent, tangent); f_c is the force
      // geom1 exerts on geom2 in that frame. Force on the pad in world:
      mjtNum f_w[3];
      mju_mulMatTVec(f_w, c.frame, f_c, 3, 3);
      Eigen::Vector3d f_pad(f_w[0], f_w[1], f_w[2]);
      if (pad_is_1) f_pad = -f_pad;
      const int s = pad_site_[k];
      const Eigen::Matrix3d R_WT = SiteRotation(d, s);
      const Eigen::Vector3d p_W(c.pos[0], c.pos[1], c.pos[2]);
      const Eigen::Vector3d o_W(d->site_xpos[3 * static_cast<std::ptrdiff_t>(s)],
                                d->site_xpos[3 * static_cast<std::ptrdiff_t>(s) + 1],
                                d->site_xpos[3 * static_cast<std::ptrdiff_t>(s) + 2]);
      const tactile::PadContact pc =
          tactile::ContactFromForceOnPad(R_WT.transpose() * (p_W - o_W), R_WT.transpose() * f_pad);
      // A contact that does not press on the sensing face (compression <= 0: an edge or side of the pad box
      // touched from the side, on the real sensor the housing) is not sensed. NaN passes this test on
      // purpose: the model flags it as an invalid reading.
      if (pc.fz <= 0.0) continue;
      contacts_[k].push_back(pc);
    }
  }
  for (int k = 0; k < 2; ++k) {
    double t = d->time;
    if (t < models_[k]->time()) {
      // The model snaps its clock to a sampling instant up to 1e-9 s ahead of a summed simulation time;
      // only a real step back is a world reset, after which the sensor restarts unloaded (a power cycle).
      if (models_[k]->time() - t < 1e-6) {
        t = models_[k]->time();
      } else {
        models_[k]->Reset(t);
      }
    }
    models_[k]->Update(t, contacts_[k]);
  }
  ++update_count_;
}

Result<TactileFrame> SimTactileFingertips::DoRead() {
  // Catch up with the latest step (the controller ran before it); at an unchanged time this only
  // re-reads the same contacts and takes no sample.
  UpdateModels();
  TactileFrame f;
  f.stamp = world_->time();
  f.tips.reserve(2);
  for (int k = 0; k < 2; ++k) f.tips.push_back(models_[k]->Sample(f.stamp));
  f.outer.assign(outer_.begin(), outer_.end());
  return {Status::Ok(), f};
}

}  // namespace tb
