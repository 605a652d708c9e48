// Checks of the MJCF under models/: every scene loads and rests without warnings, the objects have the
// masses and the cup the dimensions that models/README.md states, and the stereo cameras have the
// geometry models/common/README.md states. MuJoCo's C API is used directly.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sim/mujoco_errors.h"

#include "tests/test_scratch.h"

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Masses in kg, as listed in models/README.md (the object table).
const std::map<std::string, double>& ReadmeMasses() {
  static const std::map<std::string, double> masses = {
      {"plate", 0.350},     {"cup", 0.150},  {"knife", 0.060}, {"box", 0.100}, {"bottle", 0.350},
      {"white_box", 0.200}, {"bowl", 0.300}, {"pan", 0.400},   {"mug", 0.280},
  };
  return masses;
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

fs::path ModelsDir() { return fs::path(TB_SOURCE_DIR) / "models"; }

// Loads an MJCF file; fails the test with MuJoCo's message (which names the file and element).
ModelPtr Load(const fs::path& path) {
  tb::InstallMujocoHandlers();
  std::array<char, 1000> err{};
  ModelPtr m(mj_loadXML(path.string().c_str(), nullptr, err.data(), static_cast<int>(err.size())));
  INFO("loading " << path.string() << ": " << err.data());
  REQUIRE(m != nullptr);
  CHECK(std::string(err.data()).empty());  // compiler warnings also land here
  return m;
}

// A model holding only one object, in body "obj" at the origin with a free joint. MuJoCo 2.2.2
// resolves include paths relative to the main file's directory and rejects absolute ones, so the
// main file is written under the build tree and includes the object by a relative path.
ModelPtr LoadSingleObject(const std::string& name) {
  const fs::path dir = tb::testing::ScratchRoot() / "test_models_tmp";
  fs::create_directories(dir);
  const fs::path object = ModelsDir() / "objects" / name / (name + ".xml");
  REQUIRE(fs::exists(object));
  const fs::path rel = fs::relative(object, dir);
  const fs::path main_file = dir / (name + "_alone.xml");
  {
    std::ofstream out(main_file);
    out << "<mujoco model=\"" << name << "_alone\">\n";
    // An object with a rendered mesh (the plate) keeps its <asset> entries in <name>_assets.xml.
    const fs::path assets = ModelsDir() / "objects" / name / (name + "_assets.xml");
    if (fs::exists(assets)) out << "  <include file=\"" << fs::relative(assets, dir).generic_string() << "\"/>\n";
    out << "  <worldbody>\n"
        << "    <body name=\"obj\" pos=\"0 0 0\"><freejoint/><include file=\"" << rel.generic_string()
        << "\"/></body>\n"
        << "  </worldbody>\n"
        << "</mujoco>\n";
  }
  return Load(main_file);
}

std::vector<fs::path> SceneFiles() {
  std::vector<fs::path> scenes;
  for (const auto& entry : fs::directory_iterator(ModelsDir() / "scenes")) {
    if (entry.is_regular_file() && entry.path().extension() == ".xml") {
      scenes.push_back(entry.path());
    }
  }
  std::sort(scenes.begin(), scenes.end());
  return scenes;
}

// Element i of an mjModel/mjData array with `stride` numbers per element (3 for positions, 9 for
// rotation matrices).
const mjtNum* At(const mjtNum* array, int i, int stride) { return array + static_cast<std::ptrdiff_t>(stride) * i; }

// Column j of a row-major 3x3 rotation = local axis j expressed in the world.
std::array<double, 3> Axis(const mjtNum* xmat, int j) { return {xmat[j], xmat[3 + j], xmat[6 + j]}; }

double AngleBetween(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  const double c = mju_dot3(a.data(), b.data()) / (mju_norm3(a.data()) * mju_norm3(b.data()));
  return std::acos(std::min(1.0, std::max(-1.0, c)));
}

// Distance along a unit ray to the first geom of body `body` it hits; -1 if it hits nothing or
// hits another body first.
double RayToBody(const mjModel* m, const mjData* d, int body, const std::array<double, 3>& from,
                 const std::array<double, 3>& dir) {
  int geom = -1;
  const double dist = mj_ray(m, d, from.data(), dir.data(), nullptr, 1, -1, &geom);
  if (dist < 0 || geom < 0 || m->geom_bodyid[geom] != body) {
    return -1;
  }
  return dist;
}

}  // namespace

TEST_CASE("models/scenes holds at least the five deliverable scenes", "[models]") {
  const auto scenes = SceneFiles();
  CHECK(scenes.size() >= 5);
  for (const char* name : {"plate", "cup", "cup_knife", "box_cup_bottle", "white_box_black"}) {
    INFO("scene " << name);
    CHECK(fs::exists(ModelsDir() / "scenes" / (std::string(name) + ".xml")));
  }
}

TEST_CASE("every scene steps 1 s with no warning and its objects rest on the table", "[models]") {
  const auto scenes = SceneFiles();
  REQUIRE(scenes.size() >= 5);
  for (const auto& path : scenes) {
    INFO("scene " << path.filename().string());
    ModelPtr m = Load(path);
    DataPtr d(mj_makeData(m.get()));
    REQUIRE(d != nullptr);
    tb::ClearMujocoWarnings();

    // the objects: free bodies named after one of the known objects (the gripper is free too)
    struct Rest {
      int body;
      int qadr;
      std::array<double, 3> pos0;
      std::array<double, 3> z0;
    };
    std::vector<Rest> objects;
    mj_forward(m.get(), d.get());
    for (int j = 0; j < m->njnt; ++j) {
      if (m->jnt_type[j] != mjJNT_FREE) {
        continue;
      }
      const int b = m->jnt_bodyid[j];
      const std::string name = mj_id2name(m.get(), mjOBJ_BODY, b);
      if (ReadmeMasses().count(name) == 0) {
        continue;
      }
      const int a = m->jnt_qposadr[j];
      objects.push_back({b, a, {d->qpos[a], d->qpos[a + 1], d->qpos[a + 2]}, Axis(At(d->xmat, b, 9), 2)});
      // the scene's object has the README mass too
      INFO("object " << name);
      CHECK_THAT(m->body_subtreemass[b], Catch::Matchers::WithinRel(ReadmeMasses().at(name), 0.02));
    }
    REQUIRE(!objects.empty());

    while (d->time < 1.0) {
      mj_step(m.get(), d.get());
    }

    // no warning, through the handler or the per-type counters
    for (const auto& w : tb::MujocoWarnings()) {
      FAIL_CHECK("MuJoCo warning: " << w);
    }
    for (int i = 0; i < mjNWARNING; ++i) {
      INFO("warning type " << i);
      CHECK(d->warning[i].number == 0);
    }
    bool finite = true;
    for (int i = 0; i < m->nq; ++i) {
      finite = finite && std::isfinite(d->qpos[i]);
    }
    for (int i = 0; i < m->nv; ++i) {
      finite = finite && std::isfinite(d->qvel[i]) && std::isfinite(d->qacc[i]);
    }
    CHECK(finite);

    for (const auto& o : objects) {
      INFO("object " << mj_id2name(m.get(), mjOBJ_BODY, o.body));
      const mjtNum* q = d->qpos + o.qadr;
      CHECK(std::abs(q[2] - o.pos0[2]) < 0.01);
      CHECK(std::hypot(q[0] - o.pos0[0], q[1] - o.pos0[1]) < 0.01);
      // the object frame's origin is the bottom centre, and the table top is z = 0
      CHECK(std::abs(q[2]) < 0.003);
      CHECK(AngleBetween(Axis(At(d->xmat, o.body, 9), 2), o.z0) < 2.0 * kDeg);
    }

    // objects stand apart and clear of the parked gripper: every contact that involves an object is
    // between it and the static world (contacts within the gripper are the gripper's own business)
    std::vector<int> object_roots;
    object_roots.reserve(objects.size());
    for (const auto& o : objects) {
      object_roots.push_back(m->body_rootid[o.body]);
    }
    auto is_object = [&](int root) {
      return std::find(object_roots.begin(), object_roots.end(), root) != object_roots.end();
    };
    for (int c = 0; c < d->ncon; ++c) {
      const int b1 = m->body_rootid[m->geom_bodyid[d->contact[c].geom1]];
      const int b2 = m->body_rootid[m->geom_bodyid[d->contact[c].geom2]];
      if (!is_object(b1) && !is_object(b2)) {
        continue;
      }
      INFO("contact " << mj_id2name(m.get(), mjOBJ_GEOM, d->contact[c].geom1) << " / "
                      << mj_id2name(m.get(), mjOBJ_GEOM, d->contact[c].geom2));
      CHECK((b1 == 0 || b2 == 0));
    }
  }
}

TEST_CASE("object masses match models/README.md", "[models]") {
  for (const auto& [name, mass] : ReadmeMasses()) {
    INFO("object " << name);
    ModelPtr m = LoadSingleObject(name);
    const int body = mj_name2id(m.get(), mjOBJ_BODY, "obj");
    REQUIRE(body > 0);
    CHECK_THAT(m->body_subtreemass[body], Catch::Matchers::WithinRel(mass, 0.02));
    // a resting object's centre of mass lies above its bottom, near its vertical axis
    CHECK(At(m->body_ipos, body, 3)[2] > 0.0);
    CHECK(std::hypot(At(m->body_ipos, body, 3)[0], At(m->body_ipos, body, 3)[1]) < 0.02);
  }
}

TEST_CASE("the cup is hollow and 80 mm across, 95 mm tall, with a 4 mm wall and 6 mm bottom", "[models]") {
  ModelPtr m = LoadSingleObject("cup");
  DataPtr d(mj_makeData(m.get()));
  mj_forward(m.get(), d.get());
  const int cup = mj_name2id(m.get(), mjOBJ_BODY, "obj");
  REQUIRE(cup > 0);
  const double from_z = 0.30;

  SECTION("rays straight down into the opening reach the cup's floor, not a cap") {
    // the axis and points up to 30 mm off it: room for a 20 mm finger anywhere in the opening
    for (const auto& [x, y] : std::vector<std::pair<double, double>>{
             {0.0, 0.0}, {0.02, 0.0}, {0.0, -0.03}, {-0.021, 0.021}, {0.015, 0.025}}) {
      INFO("ray down at x=" << x << " y=" << y);
      const double dist = RayToBody(m.get(), d.get(), cup, {x, y, from_z}, {0, 0, -1});
      REQUIRE(dist > 0);
      CHECK_THAT(from_z - dist, Catch::Matchers::WithinAbs(0.006, 0.001));
    }
  }

  SECTION("outer diameter 80 mm and inner diameter 72 mm, measured away from the handle (+x)") {
    const double z = 0.05, far = 0.30;
    for (double deg : {90.0, 112.5, 135.0, 157.5}) {
      INFO("diameter at " << deg << " deg");
      const double a = deg * kDeg;
      const std::array<double, 3> u = {std::cos(a), std::sin(a), 0.0};
      const double d1 = RayToBody(m.get(), d.get(), cup, {far * u[0], far * u[1], z}, {-u[0], -u[1], 0});
      const double d2 = RayToBody(m.get(), d.get(), cup, {-far * u[0], -far * u[1], z}, {u[0], u[1], 0});
      REQUIRE(d1 > 0);
      REQUIRE(d2 > 0);
      CHECK_THAT(2 * far - d1 - d2, Catch::Matchers::WithinAbs(0.080, 0.002));
      // from the axis outwards: the inner face of the wall
      const double i1 = RayToBody(m.get(), d.get(), cup, {0, 0, z}, u);
      const double i2 = RayToBody(m.get(), d.get(), cup, {0, 0, z}, {-u[0], -u[1], 0});
      REQUIRE(i1 > 0);
      REQUIRE(i2 > 0);
      CHECK_THAT(i1 + i2, Catch::Matchers::WithinAbs(0.072, 0.002));
    }
  }

  SECTION("the rim is 95 mm above the bottom") {
    const double dist = RayToBody(m.get(), d.get(), cup, {0.0, 0.038, from_z}, {0, 0, -1});
    REQUIRE(dist > 0);
    CHECK_THAT(from_z - dist, Catch::Matchers::WithinAbs(0.095, 0.002));
  }
}

TEST_CASE("every scene has the stereo pair of models/common/README.md", "[models]") {
  const double kBaseline = 0.12, kFovyDeg = 45.0;
  const auto scenes = SceneFiles();
  REQUIRE(scenes.size() >= 5);
  for (const auto& path : scenes) {
    INFO("scene " << path.filename().string());
    ModelPtr m = Load(path);
    DataPtr d(mj_makeData(m.get()));
    mj_forward(m.get(), d.get());
    const int left = mj_name2id(m.get(), mjOBJ_CAMERA, "stereo_left");
    const int right = mj_name2id(m.get(), mjOBJ_CAMERA, "stereo_right");
    REQUIRE(left >= 0);
    REQUIRE(right >= 0);
    CHECK(mj_name2id(m.get(), mjOBJ_CAMERA, "overview") >= 0);

    const mjtNum* pl = At(d->cam_xpos, left, 3);
    const mjtNum* pr = At(d->cam_xpos, right, 3);
    const std::array<double, 3> base = {pr[0] - pl[0], pr[1] - pl[1], pr[2] - pl[2]};
    CHECK_THAT(mju_norm3(base.data()), Catch::Matchers::WithinAbs(kBaseline, 1e-9));

    // parallel optical axes (-z) and image up (+y): a rectified pair
    const mjtNum* rl = At(d->cam_xmat, left, 9);
    const mjtNum* rr = At(d->cam_xmat, right, 9);
    CHECK(AngleBetween(Axis(rl, 2), Axis(rr, 2)) < 0.1 * kDeg);
    CHECK(AngleBetween(Axis(rl, 1), Axis(rr, 1)) < 0.1 * kDeg);
    // the right camera lies along the left camera's +x (image right)
    CHECK(AngleBetween(Axis(rl, 0), base) < 0.1 * kDeg);

    // pinhole projection with f_px = (H/2) / tan(fovy/2) into the off-screen image size
    const double width = m->vis.global.offwidth, height = m->vis.global.offheight;
    CHECK(width == 1280);
    CHECK(height == 960);
    for (int cam : {left, right}) {
      CHECK(m->cam_fovy[cam] == kFovyDeg);
      const double f = 0.5 * height / std::tan(0.5 * m->cam_fovy[cam] * kDeg);
      // the table origin and the corners of the |x|,|y| <= 0.25 m working area
      for (const auto& p : std::vector<std::array<double, 3>>{
               {0, 0, 0}, {0.25, 0.25, 0}, {-0.25, 0.25, 0}, {0.25, -0.25, 0}, {-0.25, -0.25, 0}}) {
        INFO("camera " << mj_id2name(m.get(), mjOBJ_CAMERA, cam) << ", point " << p[0] << " " << p[1]);
        const mjtNum* c = At(d->cam_xpos, cam, 3);
        const std::array<double, 3> rel = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
        std::array<double, 3> pc{};
        mju_mulMatTVec(pc.data(), At(d->cam_xmat, cam, 9), rel.data(), 3, 3);
        const double depth = -pc[2];  // the camera looks along its -z
        REQUIRE(depth > 0);
        const double u = 0.5 * width + f * pc[0] / depth;
        const double v = 0.5 * height - f * pc[1] / depth;
        CHECK(u >= 0);
        CHECK(u < width);
        CHECK(v >= 0);
        CHECK(v < height);
      }
    }

    // the rig's optical axis (mid-baseline) meets the table plane near the origin, pitched 45 deg down
    const std::array<double, 3> mid = {0.5 * (pl[0] + pr[0]), 0.5 * (pl[1] + pr[1]), 0.5 * (pl[2] + pr[2])};
    const std::array<double, 3> axis = {-rl[2], -rl[5], -rl[8]};
    REQUIRE(axis[2] < 0);
    const double t = -mid[2] / axis[2];
    CHECK(std::hypot(mid[0] + t * axis[0], mid[1] + t * axis[1]) < 0.01);
    CHECK_THAT(std::asin(-axis[2]) / kDeg, Catch::Matchers::WithinAbs(45.0, 0.1));
  }
}
