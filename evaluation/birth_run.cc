#include "evaluation/birth_run.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "algorithms/grasping/outcome.h"
#include "campaign/campaign_spec.h"
#include "campaign/trial_runner.h"
#include "evaluation/edge_truth.h"
#include "evaluation/png_output.h"
#include "evaluation/scoring.h"
#include "evaluation/surface_truth.h"
#include "sim/render/sim_stereo_camera.h"
#include "sim/world.h"

namespace tb {
namespace {

using json = nlohmann::json;
using objectbirth::AccumulatedPrimitive;
using objectbirth::Accumulator;
using objectbirth::FrameUpdate;

// Distance from a point in a geom's frame to its surface.
double GeomSurfaceDistance(int type, const double* size, const Eigen::Vector3d& q) {
  switch (type) {
    case mjGEOM_BOX: {
      const Eigen::Vector3d h(size[0], size[1], size[2]);
      const Eigen::Vector3d e = q.cwiseAbs() - h;
      if ((e.array() <= 0).all()) return -e.maxCoeff();  // inside: to the nearest face
      return e.cwiseMax(0.0).norm();
    }
    case mjGEOM_SPHERE:
      return std::abs(q.norm() - size[0]);
    case mjGEOM_CAPSULE: {
      const double z = std::clamp(q.z(), -size[1], size[1]);
      return std::abs((q - Eigen::Vector3d(0, 0, z)).norm() - size[0]);
    }
    case mjGEOM_CYLINDER: {
      const double r = q.head<2>().norm(), R = size[0], h = size[1];
      const double dr = r - R, dz = std::abs(q.z()) - h;
      if (dr <= 0 && dz <= 0) return std::min(-dr, -dz);
      return std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
    }
    case mjGEOM_ELLIPSOID: {
      const Eigen::Vector3d s(size[0], size[1], size[2]);
      const double k = q.cwiseQuotient(s).norm();
      if (k < 1e-12) return s.minCoeff();
      return (q - q / k).norm();  // to the radial projection onto the surface
    }
    default:
      return std::numeric_limits<double>::infinity();
  }
}

// Bodies whose name starts with "gripper".
std::vector<int> GripperBodies(const mjModel* m) {
  std::vector<int> out;
  for (int b = 0; b < m->nbody; ++b) {
    const char* n = mj_id2name(m, mjOBJ_BODY, b);
    if (n != nullptr && std::string(n).rfind("gripper", 0) == 0) out.push_back(b);
  }
  return out;
}

uint64_t VoxelKey(const Eigen::Vector3d& p, double cell) {
  auto c = [&](double v) {
    return static_cast<uint64_t>(static_cast<int64_t>(std::floor(v / cell)) + (1 << 20)) & 0x1fffff;
  };
  return (c(p.x()) << 42) | (c(p.y()) << 21) | c(p.z());
}

// Points hashed in cells of `cell`: is any within `cell` of a query?
class PointHash {
 public:
  explicit PointHash(double cell) : cell_(cell) {}
  void Add(const Eigen::Vector3d& p) { cells_[VoxelKey(p, cell_)].push_back(p); }
  bool AnyWithin(const Eigen::Vector3d& q, double r) const {
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = cells_.find(VoxelKey(q + cell_ * Eigen::Vector3d(dx, dy, dz), cell_));
          if (it == cells_.end()) continue;
          for (const Eigen::Vector3d& p : it->second)
            if ((p - q).norm() <= r) return true;
        }
    return false;
  }

 private:
  double cell_;
  std::unordered_map<uint64_t, std::vector<Eigen::Vector3d>> cells_;
};

enum Label : char { kObject = 'o', kGripper = 'g', kBackground = 'b' };

json ToJson(const BirthFrameScore& s) {
  return {{"frame", s.frame},
          {"model", s.model},
          {"on_object", s.on_object},
          {"precision", s.precision},
          {"background_in_model", s.background_in_model},
          {"background_decided", s.background_decided},
          {"background_rejection", s.background_rejection},
          {"gripper_residue", s.gripper_in_model},
          {"coverage", s.coverage},
          {"truth_edges", s.truth_edges},
          {"round_edges", s.round_edges},
          {"coverage_round", s.coverage_round},
          {"coverage_rigid", s.coverage_rigid}};
}

json ToJson(const FrameUpdate& u) {
  return {{"frame", u.frame},
          {"extracted", u.extracted},
          {"predicted", u.predicted},
          {"confirmed", u.confirmed},
          {"explained", u.explained},
          {"added", u.added},
          {"forgotten", u.forgotten},
          {"gripper_removed", u.gripper_removed},
          {"size", u.size},
          {"model", u.model},
          {"ms", u.ms}};
}

// The referee of one birth run: labels each primitive at its birth by ground truth (object surface
// within tolerance, gripper surface within tolerance, else background), scores both accumulators
// after every frame, collects the object's true visible edges, and draws the frame picture.
class BirthReferee : public objectbirth::BirthObserver {
 public:
  BirthReferee(const ExperimenterView& view, const std::string& target, const Accumulator* baseline,
               const StereoCalibration& believed, double tolerance, bool images)
      : view_(view), target_(target), baseline_(baseline), believed_(believed), tol_(tolerance), images_(images) {
    camera_ = view.truth_camera();
    const SimWorld* w = view.world();
    if (camera_ == nullptr || w == nullptr) throw std::runtime_error("birth: the referee needs the simulated camera");
    m_ = w->model();
    d_ = w->data();
    body_ = mj_name2id(m_, mjOBJ_BODY, target.c_str());
    if (body_ < 0) throw std::runtime_error("birth: no body '" + target + "' to score against");
    gripper_ = GripperBodies(m_);
    geometry_ = RectifiedGeometry::FromCalibration(believed);
  }

  void OnFrame(int frame, const StereoFrame& images, const StereoPerception& /*perception*/, const Accumulator& acc,
               const FrameUpdate& /*update*/) override {
    const Eigen::Isometry3d X_WC1 = camera_->calibration().X_WC1;  // truth (the simulated rig)
    Label(acc, &labels_);
    if (baseline_ != nullptr) Label(*baseline_, &labels_base_);
    const Eigen::Isometry3d X_OW = view_.ObjectPose(target_).inverse();
    CollectEdges(X_WC1, X_OW);
    scores_.push_back(Score(acc, labels_, frame, X_WC1, X_OW));
    if (baseline_ != nullptr) scores_base_.push_back(Score(*baseline_, labels_base_, frame, X_WC1, X_OW));
    if (images_) pictures_.push_back(Draw(images.left, acc, frame, scores_.back()));
  }

  const std::vector<BirthFrameScore>& scores() const { return scores_; }
  const std::vector<BirthFrameScore>& baseline_scores() const { return scores_base_; }
  const std::vector<cv::Mat>& pictures() const { return pictures_; }
  // Per model primitive of `acc` (in order of Model()): its label at birth ('o', 'g', 'b') and the true
  // distance to the gripper now [m].
  std::string ModelLabels(const Accumulator& acc) const {
    std::string out;
    for (const AccumulatedPrimitive& a : acc.Model()) {
      auto it = labels_.find(a.id);
      out.push_back(it == labels_.end() ? '?' : it->second);
    }
    return out;
  }
  std::vector<double> ModelGripperDistances(const Accumulator& acc) const {
    const Eigen::Isometry3d X_WC1 = camera_->calibration().X_WC1;
    std::vector<double> out;
    for (const AccumulatedPrimitive& a : acc.Model()) out.push_back(GripperDistance(X_WC1 * a.p.X));
    return out;
  }
  // Per model primitive of `acc` (in order of Model()): its true distance to the object now.
  std::vector<double> ModelDistances(const Accumulator& acc) const {
    const Eigen::Isometry3d X_WC1 = camera_->calibration().X_WC1;
    std::vector<double> out;
    for (const AccumulatedPrimitive& a : acc.Model()) out.push_back(BodySurfaceDistance(m_, d_, body_, X_WC1 * a.p.X));
    return out;
  }

 private:
  double GripperDistance(const Eigen::Vector3d& p_W) const {
    double best = std::numeric_limits<double>::infinity();
    for (int b : gripper_) best = std::min(best, BodySurfaceDistance(m_, d_, b, p_W));
    return best;
  }

  void Label(const Accumulator& acc, std::unordered_map<int64_t, char>* labels) {
    const Eigen::Isometry3d X_WC1 = camera_->calibration().X_WC1;
    std::unordered_set<int64_t> born(acc.born_last().begin(), acc.born_last().end());
    for (const AccumulatedPrimitive& a : acc.primitives()) {
      if (!born.count(a.id)) continue;
      const Eigen::Vector3d p = X_WC1 * a.p.X;
      char l = kBackground;
      if (BodySurfaceDistance(m_, d_, body_, p) <= tol_)
        l = kObject;
      else if (GripperDistance(p) <= tol_)
        l = kGripper;
      (*labels)[a.id] = l;
      if (l == kBackground) ++background_born_[&acc][a.born];
    }
  }

  // The object's true visible edges in the left view, in the object frame, 2 mm voxels.
  void CollectEdges(const Eigen::Isometry3d& X_WC1, const Eigen::Isometry3d& X_OW) {
    Result<StereoTruth> t = camera_->RenderTruth();
    if (!t.ok()) throw std::runtime_error("birth: ground truth render: " + t.status.ToString());
    const RigIntrinsics rig = CheckIdentityRectification(camera_->calibration());
    EdgeTruthInput in;
    in.depth = t.value.depth_left;
    in.body = t.value.body_left;
    in.geom = t.value.geom_left;
    in.normal = SurfaceNormals(m_, d_, in.depth, in.geom, rig.K1, X_WC1, &in.surface);
    in.K = rig.K1;
    const EdgeTruth edges(in);
    for (const EdgeTruth::Crack& c : edges.cracks()) {
      if (c.geom < 0 || m_->geom_bodyid[c.geom] != body_ || !c.X.allFinite()) continue;
      const Eigen::Vector3d p_O = X_OW * (X_WC1 * c.X.cast<double>());
      const uint64_t k = VoxelKey(p_O, 0.002);
      if (!edge_keys_.insert(k).second) continue;
      edge_points_.push_back(p_O);
      // The paper's stated limitation: an occluding contour of a round surface is not a fixed curve
      // on the object, so it cannot move rigidly. Such a boundary point: an occluding (body or depth)
      // boundary whose nearer side is a curved geom (or, for the polygonal cup, a wall segment: a
      // box less than 1 cm wide in both horizontal axes).
      const int type = m_->geom_type[c.geom];
      const double* sz = m_->geom_size + 3 * static_cast<std::ptrdiff_t>(c.geom);
      const bool curved = type == mjGEOM_CYLINDER || type == mjGEOM_ELLIPSOID || type == mjGEOM_SPHERE ||
                          type == mjGEOM_CAPSULE ||
                          (type == mjGEOM_BOX && std::min(sz[0], sz[1]) < 0.005 && sz[2] > 0.02);
      edge_round_.push_back(curved && (c.kind & (kEdgeBody | kEdgeDepth)) != 0 && (c.kind & kEdgeCrease) == 0);
    }
  }

  BirthFrameScore Score(const Accumulator& acc, const std::unordered_map<int64_t, char>& labels, int frame,
                        const Eigen::Isometry3d& X_WC1, const Eigen::Isometry3d& X_OW) {
    BirthFrameScore s;
    s.frame = frame;
    PointHash model_O(tol_);
    const int window = acc.params().bayes.window;
    for (const AccumulatedPrimitive& a : acc.primitives()) {
      if (!acc.InModel(a)) continue;
      ++s.model;
      const Eigen::Vector3d p_W = X_WC1 * a.p.X;
      if (BodySurfaceDistance(m_, d_, body_, p_W) <= tol_) ++s.on_object;
      auto it = labels.find(a.id);
      const char l = it == labels.end() ? static_cast<char>(kBackground) : it->second;
      if (l == kBackground && a.born <= frame - window) ++s.background_in_model;
      if (l == kGripper) ++s.gripper_in_model;
      model_O.Add(X_OW * p_W);
    }
    for (const auto& [born, n] : background_born_[&acc]) {
      if (born <= frame - window) s.background_decided += n;
    }
    s.precision = s.model > 0 ? static_cast<double>(s.on_object) / s.model : 0.0;
    s.background_rejection =
        s.background_decided > 0 ? 1.0 - static_cast<double>(s.background_in_model) / s.background_decided : 1.0;
    int covered = 0, round = 0, round_covered = 0;
    for (size_t i = 0; i < edge_points_.size(); ++i) {
      const bool hit = model_O.AnyWithin(edge_points_[i], tol_);
      covered += hit ? 1 : 0;
      if (edge_round_[i]) ++round, round_covered += hit ? 1 : 0;
    }
    s.truth_edges = static_cast<int>(edge_points_.size());
    s.round_edges = round;
    s.coverage_round = round > 0 ? static_cast<double>(round_covered) / round : 0.0;
    const int rigid = s.truth_edges - round;
    s.coverage_rigid = rigid > 0 ? static_cast<double>(covered - round_covered) / rigid : 0.0;
    s.coverage = edge_points_.empty() ? 0.0 : static_cast<double>(covered) / edge_points_.size();
    return s;
  }

  // Fig. 13's colours: grey = confidence below the cut, green = confirmed in this frame, red = not.
  cv::Mat Draw(const cv::Mat& left, const Accumulator& acc, int frame, const BirthFrameScore& s) const {
    cv::Mat img = left.clone();
    cv::Mat dim;
    img.convertTo(dim, -1, 0.6, 0);
    img = dim;
    for (const AccumulatedPrimitive& a : acc.primitives()) {
      cv::Point2d p;
      double th = 0;
      if (!ProjectPrimitive(a.p, geometry_, 0, &p, &th)) continue;
      const cv::Point2d dir(4 * std::cos(th), 4 * std::sin(th));
      cv::Scalar col = a.confidence < acc.params().bayes.keep ? cv::Scalar(150, 150, 150)
                       : a.confirmed                          ? cv::Scalar(0, 230, 0)
                                                              : cv::Scalar(0, 0, 255);
      cv::line(img, p - dir, p + dir, col, 1, cv::LINE_AA);
    }
    char buf[200];
    std::snprintf(buf, sizeof buf, "frame %d  model %d  precision %.0f%%  coverage %.0f%%", frame, s.model,
                  100 * s.precision, 100 * s.coverage);
    cv::putText(img, buf, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    cv::putText(img, "green confirmed  red not confirmed  grey low confidence", {8, img.rows - 10},
                cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    return img;
  }

  const ExperimenterView& view_;
  std::string target_;
  const Accumulator* baseline_;
  StereoCalibration believed_;
  double tol_;
  bool images_;
  SimStereoCamera* camera_ = nullptr;
  const mjModel* m_ = nullptr;
  const mjData* d_ = nullptr;
  int body_ = -1;
  std::vector<int> gripper_;
  RectifiedGeometry geometry_;
  std::unordered_map<int64_t, char> labels_, labels_base_;
  std::map<const Accumulator*, std::map<int, int>> background_born_;
  std::unordered_set<uint64_t> edge_keys_;
  std::vector<Eigen::Vector3d> edge_points_;
  std::vector<bool> edge_round_;
  std::vector<BirthFrameScore> scores_, scores_base_;
  std::vector<cv::Mat> pictures_;
};

std::string Ply(const std::vector<AccumulatedPrimitive>& model, const Eigen::Isometry3d& X_EC1) {
  std::ostringstream o;
  o << "ply\nformat ascii 1.0\ncomment graspbed birth of an object: accumulated 3D primitives, TCP frame [m]\n"
    << "element vertex " << model.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
    << "property float tx\nproperty float ty\nproperty float tz\n"
    << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float confidence\nend_header\n";
  o.precision(6);
  for (const AccumulatedPrimitive& a : model) {
    const Eigen::Vector3d X = X_EC1 * a.p.X, t = X_EC1.linear() * a.p.t;
    auto c = [](double v) { return static_cast<int>(std::lround(255 * std::clamp(v, 0.0, 1.0))); };
    const cv::Vec3d& m = a.p.c_middle;
    o << X.x() << " " << X.y() << " " << X.z() << " " << t.x() << " " << t.y() << " " << t.z() << " " << c(m[0]) << " "
      << c(m[1]) << " " << c(m[2]) << " " << a.confidence << "\n";
  }
  return o.str();
}

// The frames as a video through cv::VideoWriter: MP4 (mp4v), else Motion-JPEG AVI. Returns the file
// name and its bytes ("" if neither codec is available).
std::pair<std::string, std::string> Video(const std::vector<cv::Mat>& frames) {
  if (frames.empty()) return {};
  const std::filesystem::path tmp = std::filesystem::temp_directory_path() / ("tb_birth_" + std::to_string(::getpid()));
  const std::pair<const char*, int> codecs[] = {{".mp4", cv::VideoWriter::fourcc('m', 'p', '4', 'v')},
                                                {".avi", cv::VideoWriter::fourcc('M', 'J', 'P', 'G')}};
  for (const auto& [ext, fourcc] : codecs) {
    const std::string path = tmp.string() + ext;
    cv::VideoWriter w(path, fourcc, 6.0, frames[0].size());
    if (!w.isOpened()) continue;
    for (const cv::Mat& f : frames) w.write(f);
    w.release();
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::filesystem::remove(path);
    if (!bytes.empty()) return {std::string("accumulation") + ext, bytes};
  }
  return {};
}

std::string Slug(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

}  // namespace

double BodySurfaceDistance(const mjModel* m, const mjData* d, int body, const Eigen::Vector3d& p_W) {
  double best = std::numeric_limits<double>::infinity();
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] != body || m->geom_group[g] > 2) continue;
    const mjtNum* xpos = d->geom_xpos + 3 * static_cast<std::ptrdiff_t>(g);
    const Eigen::Vector3d x(xpos[0], xpos[1], xpos[2]);
    Eigen::Matrix3d R;
    for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = d->geom_xmat[9 * g + i];
    best = std::min(best, GeomSurfaceDistance(m->geom_type[g], m->geom_size + 3 * static_cast<std::ptrdiff_t>(g),
                                              R.transpose() * (p_W - x)));
  }
  return best;
}

std::vector<BirthRun> RunBirthGrasps(const BirthOptions& o, const Scenario& scenario, reporting::OutputFiles* files) {
  TrialRunner runner(scenario);
  const int slots = runner.slots();
  if (slots <= 0) throw std::runtime_error(o.scenario + ": no grasp to start from: the scenario plans no grasps");
  std::vector<std::string> names;
  for (const ScriptedGrasp& g : scenario.grasps) names.push_back(g.name);
  for (const std::string& want : o.grasps) {
    if (std::find(names.begin(), names.end(), want) == names.end())
      throw std::invalid_argument(o.scenario + ": --grasp '" + want + "': no such grasp in the scenario");
  }

  reporting::OutputFiles& out = *files;
  std::vector<BirthRun> runs;
  const std::string stem = std::filesystem::path(scenario.scene).stem().string();
  BirthRun* current = nullptr;
  std::string calibration_error;
  runner.set_after_grasp([&](const TrialRecord& rec, Robot& robot, const ExperimenterView& view) {
    BirthRun& r = *current;
    r.target = rec.target;
    r.outcome = ToString(rec.outcome);
    if (!IsRobotSuccess(rec.outcome)) return;  // a failed grasp: recorded, no birth
    StereoCalibration believed = robot.camera->calibration();
    const StereoCamera* truth_camera = view.truth_camera();  // scoring only
    if (truth_camera == nullptr) throw std::logic_error("birth: the trial runner has no truth camera");
    if (scenario.camera_calibration == "estimated") {
      // The trial runner calibrated already: robot.camera is seen through its estimate.
      const Eigen::Isometry3d truth = truth_camera->calibration().X_WC1;
      r.calibrated = true;
      r.corners_seen = runner.hand_eye_corners();
      r.calib_mm = 1000 * (believed.X_WC1.translation() - truth.translation()).norm();
      r.calib_deg = Eigen::AngleAxisd(believed.X_WC1.linear() * truth.linear().transpose()).angle() * 180 / M_PI;
    } else if (o.calibration == "estimated") {
      const objectbirth::HandEyeResult he = objectbirth::CalibrateHandEye(robot, o.hand_eye);
      r.corners_seen = he.corners_seen;
      if (!he.ok) {
        calibration_error = "hand-eye calibration: " + he.error;
        return;
      }
      const Eigen::Isometry3d truth = truth_camera->calibration().X_WC1;
      r.calibrated = true;
      r.calib_mm = 1000 * (he.X_WC1.translation() - truth.translation()).norm();
      r.calib_deg = Eigen::AngleAxisd(he.X_WC1.linear() * truth.linear().transpose()).angle() * 180 / M_PI;
      r.calib_rms_mm = 1000 * he.rms;
      believed.X_WC1 = he.X_WC1;
    }
    const RectifiedGeometry geometry = RectifiedGeometry::FromCalibration(believed);
    Accumulator acc(geometry, believed.image_size, o.params.accumulator);
    objectbirth::AccumulatorParams base_params = o.params.accumulator;
    base_params.prune = false;
    Accumulator base(geometry, believed.image_size, base_params);
    BirthReferee referee(view, rec.target, &base, believed, o.surface_tolerance, o.images);
    const objectbirth::BirthResult b =
        objectbirth::RunObjectBirth(robot, believed, o.front_end, o.params, &acc, &base, &referee);
    r.ran = !b.updates.empty();
    r.error = b.error;
    r.frames = b.frames;
    r.turned_deg = b.turned_deg;
    r.front_end_ms = b.front_end_ms;
    r.accumulate_ms = b.accumulate_ms;
    if (!r.ran) return;
    r.model = static_cast<int>(acc.Model().size());
    json dist = json::array();
    for (double v : referee.ModelDistances(acc)) dist.push_back(std::round(v * 1e5) / 100);  // mm, 0.01
    json gdist = json::array();
    for (double v : referee.ModelGripperDistances(acc)) gdist.push_back(std::round(v * 1e5) / 100);
    r.last = referee.scores().back();
    r.last_base = referee.baseline_scores().back();
    json scores = json::array(), base_scores = json::array(), updates = json::array();
    for (const BirthFrameScore& s : referee.scores()) scores.push_back(ToJson(s));
    for (const BirthFrameScore& s : referee.baseline_scores()) base_scores.push_back(ToJson(s));
    for (const FrameUpdate& u : b.updates) updates.push_back(ToJson(u));
    r.detail = {{"grasp", r.grasp},
                {"target", r.target},
                {"outcome", r.outcome},
                {"error", r.error},
                {"frames", r.frames},
                {"turned_deg", r.turned_deg},
                {"front_end_ms", r.front_end_ms},
                {"accumulate_ms", r.accumulate_ms},
                {"model", r.model},
                {"calibration", o.calibration},
                {"hand_eye",
                 {{"corners_seen", r.corners_seen},
                  {"error_mm", r.calib_mm},
                  {"error_deg", r.calib_deg},
                  {"rms_mm", r.calib_rms_mm}}},
                {"updates", updates},
                {"scores", scores},
                {"scores_no_pruning", base_scores},
                {"model_distance_mm", dist},
                {"model_gripper_distance_mm", gdist},
                {"model_labels", referee.ModelLabels(acc)}};
    const std::string dir = (std::filesystem::path(o.out_dir) / (stem + "_" + Slug(r.grasp))).string();
    Result<EndEffectorState> ee = robot.arm->Read();
    const Eigen::Isometry3d X_EC1 = (believed.X_WC1.inverse() * ee.value.X_WE).inverse();
    out.Add(dir + "/model.ply", Ply(acc.Model(), X_EC1));
    out.Add(dir + "/birth.json", r.detail.dump(1) + "\n");
    if (o.images) {
      const std::vector<cv::Mat>& pics = referee.pictures();
      for (size_t k = 0; k < pics.size(); ++k) {
        char name[64];
        std::snprintf(name, sizeof name, "/frames/frame_%02zu.png", k);
        AddPng(&out, dir + name, pics[k]);
      }
      auto [video_name, bytes] = Video(pics);
      if (!video_name.empty()) out.Add(dir + "/" + video_name, std::move(bytes));
    }
  });
  for (int slot = 0; slot < slots; ++slot) {
    const std::string name =
        slot < static_cast<int>(names.size()) ? names[static_cast<size_t>(slot)] : std::to_string(slot);
    if (!o.grasps.empty() && std::find(o.grasps.begin(), o.grasps.end(), name) == o.grasps.end()) continue;
    runs.emplace_back();
    runs.back().grasp = name;
    current = &runs.back();
    const TrialRecord rec = runner.Run(o.layout * slots + slot);
    if (!calibration_error.empty()) throw std::runtime_error(o.scenario + ": " + calibration_error);
    if (runs.back().outcome.empty()) {  // the hook did not run (simulation error, empty slot)
      runs.back().outcome = ToString(rec.outcome);
      runs.back().error = rec.error;
    }
    std::fprintf(
        stderr, "birth: %s (%s): %s%s\n", name.c_str(), runs.back().target.c_str(), runs.back().outcome.c_str(),
        runs.back().ran ? ""
                        : (", no birth phase" + (runs.back().error.empty() ? "" : ": " + runs.back().error)).c_str());
  }
  return runs;
}

}  // namespace tb
