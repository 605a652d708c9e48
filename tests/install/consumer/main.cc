// Uses the installed libraries as another project would: two parallel edges 60 mm apart, seen in a
// camera frame, go to the world (perception), are related (relations) and give the 8 EGAs of the pair
// (grasping); the first EGA's pose survives a JSON round trip (drivers). Each result is checked against
// its closed form (algorithms/grasping/ega.h); exit 1 on any mismatch.
#include <cmath>
#include <cstdio>
#include <string>

#include "algorithms/grasping/ega.h"
#include "algorithms/perception/primitive3d.h"
#include "algorithms/relations/primitive_relations.h"
#include "devices/drivers/stream_json.h"

int main() {
  tb::StereoCalibration calibration;  // camera frame -> world: 90 deg about z, then 0.1 m up
  calibration.X_WC1.linear() = Eigen::AngleAxisd(EIGEN_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  calibration.X_WC1.translation() = Eigen::Vector3d(0, 0, 0.1);
  tb::GraspPrimitive edge[2];
  for (int i = 0; i < 2; ++i) {
    tb::Primitive3D p;
    p.X = Eigen::Vector3d(i == 0 ? -0.03 : 0.03, 0, 0);
    p.t = Eigen::Vector3d(0, -1, 0);
    const tb::Primitive3D w = tb::ToWorld(p, calibration);  // X = (0, -+0.03, 0.1), t = (1, 0, 0)
    edge[i].X = w.X;
    edge[i].t = w.t;
  }
  std::array<tb::GraspHypothesis, tb::kEgasPerPair> egas;
  tb::PairStatus status = tb::PairStatus::kCollinear;
  const int n = tb::GenerateEgas(edge[0], edge[1], tb::EgaParams{}, &egas, &status);
  // n_p = +z (towards the cameras); EGA1(1): TCP = X1 - (grasp_depth - tip_offset) n_p, approach -z.
  const Eigen::Vector3d tcp = egas[0].X_WE.translation(), approach = egas[0].X_WE.linear().col(2);
  const std::string text = tb::stream::PoseJson(egas[0].X_WE).dump();  // exact: ega.h's doubles survive it
  const tb::Pose back = tb::stream::PoseFrom(tb::stream::Json::parse(text), "X_WE");
  const bool ok = status == tb::PairStatus::kOk && n == 8 && egas[0].type == tb::EgaType::kPinch &&
                  egas[7].type == tb::EgaType::kWide && (tcp - Eigen::Vector3d(0, -0.03, 0.095)).norm() < 1e-12 &&
                  (approach - Eigen::Vector3d(0, 0, -1)).norm() < 1e-12 && std::abs(egas[7].opening - 0.1) < 1e-15 &&
                  std::abs(tb::Coplanarity(edge[0].X, edge[0].t, edge[1].X, edge[1].t) - 1.0) < 1e-12 &&
                  std::abs(tb::Parallelism(edge[0].t, edge[1].t) - 1.0) < 1e-6 && back.isApprox(egas[0].X_WE, 0.0);
  std::printf("consumer: %s (pair %s), %d EGAs, EGA1 TCP (%.4f, %.4f, %.4f), approach (%.1f, %.1f, %.1f)\n",
              ok ? "ok" : "FAILED", tb::ToString(status), n, tcp.x(), tcp.y(), tcp.z(), approach.x(), approach.y(),
              approach.z());
  return ok ? 0 : 1;
}
