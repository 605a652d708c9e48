#include <catch2/catch.hpp>

#include <cstdio>
#include <iostream>

#include "algorithms/haptics/touch_readout.h"
#include "algorithms/surfaces/haptic_verification.h"
#include "devices/motion.h"
#include "sim/sim_rig.h"

TEST_CASE("debug probe gripper wrench", "[debug]") {
  tb::SimRigOptions ro;
  ro.fingertips = "microjoystick";
  tb::SimRig rig(TB_SOURCE_DIR "/models/scenes/white_box_mat.xml", ro);
  tb::Robot& r = rig.robot();
  auto show = [&](const char* what) {
    auto st = r.arm->read();
    std::printf("%s: t=%.2f f=(%.2f %.2f %.2f) p=(%.3f %.3f %.3f)\n", what, r.clock->now(), st.value.wrench.force.x(),
                st.value.wrench.force.y(), st.value.wrench.force.z(), st.value.X_WE.translation().x(),
                st.value.X_WE.translation().y(), st.value.X_WE.translation().z());
  };
  tb::GripperCommand open;
  open.width = 0.1;
  open.speed = 0.1;
  (void)tb::GripperMoveAndWait(r, open);
  (void)tb::Wait(r, 1.0);
  show("waited");
  tb::surfaces::ProbeParams pp;
  pp.X_ET.translation() = Eigen::Vector3d(0, 0, 0.046);
  const Eigen::Vector3d M(0.1, 0.2, 0.002), n(0, 0, 1);
  const tb::Pose via = tb::surfaces::ProbePose(M + 0.11 * n, n, pp.X_ET);
  tb::Guard g;
  g.max_force = 0;
  g.max_touch = 0;
  const tb::Pose cur = r.arm->read().value.setpoint;
  std::printf("cur R=\n%s\nvia R=\n", "");
  std::cout << cur.linear() << "\n" << via.linear() << "\n" << via.translation().transpose() << "\n";
  for (int k = 0; k < 40; ++k) {
    tb::Pose sp = cur;
    auto m = tb::MoveLinear(r, via, 0.1, g);
    (void)m;
    break;
  }
  show("at via");
  (void)tb::Wait(r, 1.0);
  show("waited");
  tb::surfaces::ProbeTip tip;
  const tb::haptics::FsrTouchReadout readout(tip.readout, {tip.calibration, tip.calibration});
  tb::haptics::VisualMono vm;
  vm.M = M;
  vm.n = n;
  auto rec = tb::surfaces::ProbeMono(r, readout, tip, vm, pp);
  std::printf("outcome %s %s travelled %.3f force %.2f dur %.2f\n", tb::surfaces::ToString(rec.outcome),
              rec.reason.c_str(), rec.travelled, rec.stop_force_n, rec.duration_s);
  if (rec.ms.tactile) std::cout << rec.ms.tactile->X.transpose() << " n " << rec.ms.tactile->n.transpose() << "\n";
}
