// Pad mechanics: contact forces → quadrant loads, against statics and the paper's eq. 7/8.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "sim/tactile/pad_mechanics.h"

using namespace tb::tactile;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
enum { N = 0, S = 1, E = 2, W = 3 };

PadMechanicsConfig Nav() { return MakePresetConfig(TactilePreset::kMicroNav).mechanics; }
PadMechanicsConfig Joy() { return MakePresetConfig(TactilePreset::kMicroJoystick).mechanics; }

double Sum(const PadLoad& l) { return l.q[0] + l.q[1] + l.q[2] + l.q[3]; }

}  // namespace

TEST_CASE("a centred normal press gives four equal quadrants", "[tactile][mechanics]") {
  for (const PadMechanicsConfig& cfg : {Nav(), Joy()}) {
    const PadLoad l = PadMechanics(cfg).Distribute({PadContact{0, 0, 0, 0, 3.0}});
    REQUIRE(l.valid);
    for (double q : l.q) {
      CHECK_THAT(q, WithinAbs(0.75, 1e-15));
    }
  }
}

TEST_CASE("ContactFromForceOnPad turns a push into the pad into compression", "[tactile][mechanics]") {
  const PadContact c = ContactFromForceOnPad({0.001, -0.002, 0.5}, {0.3, -0.4, -2.0});
  CHECK(c.x == 0.001);
  CHECK(c.y == -0.002);
  CHECK(c.fx == 0.3);
  CHECK(c.fy == -0.4);
  CHECK(c.fz == 2.0);
}

TEST_CASE("cap sense: tangential force follows eq. 7 (each quadrant +-alpha T)", "[tactile][mechanics]") {
  const PadMechanicsConfig cfg = Nav();
  const PadMechanics m(cfg);
  // 10° lean towards north, below the 22.5° knee: N − S = 2α·T, E = W = F/4.
  const double F = 2.0, T = F * std::tan(10.0 * kDeg);
  const PadLoad l = m.Distribute({PadContact{0, 0, T, 0, F}});
  CHECK_THAT(l.q[N], WithinRel(F / 4 + cfg.alpha * T, 1e-12));
  CHECK_THAT(l.q[S], WithinRel(F / 4 - cfg.alpha * T, 1e-12));
  CHECK_THAT(l.q[E], WithinRel(F / 4, 1e-12));
  CHECK_THAT(l.q[W], WithinRel(F / 4, 1e-12));
  // Towards east raises E.
  const PadLoad le = m.Distribute({PadContact{0, 0, 0, T, F}});
  CHECK(le.q[E] > le.q[W]);
  CHECK_THAT(le.q[E] - le.q[W], WithinRel(2 * cfg.alpha * T, 1e-12));
}

TEST_CASE("lever sense with dead zone: nothing below 22 deg, then -2 alpha tan(phi - 22 deg)", "[tactile][mechanics]") {
  const PadMechanicsConfig cfg = Joy();
  const PadMechanics m(cfg);
  const double F = 3.0;
  for (double deg : {0.0, 5.0, 11.25, 21.9}) {
    const PadLoad l = m.Distribute({PadContact{0, 0, F * std::tan(deg * kDeg), 0, F}});
    for (double q : l.q) {
      CHECK_THAT(q, WithinAbs(F / 4, 1e-12));
    }
  }
  for (double deg : {30.0, 40.0}) {
    const PadLoad l = m.Distribute({PadContact{0, 0, F * std::tan(deg * kDeg), 0, F}});
    // A lean towards north loads south (the stick levers about its pivot).
    const double expected = -2.0 * cfg.alpha * std::tan((deg - 22.0) * kDeg);
    CHECK_THAT((l.q[N] - l.q[S]) / Sum(l), WithinAbs(expected, 1e-12));
    CHECK(l.q[S] > l.q[N]);
  }
  // The stick ignores where on its cap the force lands (paper assumption 3).
  const PadLoad off = m.Distribute({PadContact{0.002, 0.001, 0, 0, F}});
  for (double q : off.q) {
    CHECK_THAT(q, WithinAbs(F / 4, 1e-12));
  }
}

TEST_CASE("MicroNav response falls past the knee like the paper's Table 7", "[tactile][mechanics]") {
  const PadMechanics m(Nav());
  auto p_ns = [&](double deg) {
    const PadLoad l = m.Distribute({PadContact{0, 0, std::tan(deg * kDeg), 0, 1.0}});
    return (l.q[N] - l.q[S]) / Sum(l);
  };
  // Paper β = 0, after subtracting P0: 0.389 at 22.5°, 0.311 at 33.75° → ratio 0.80.
  CHECK_THAT(p_ns(33.75) / p_ns(22.5), WithinAbs(0.311 / 0.389, 0.02));
  CHECK(p_ns(28.125) < p_ns(22.5));
}

TEST_CASE("an off-centre press loads the near quadrant: P = offset / r", "[tactile][mechanics]") {
  const PadMechanicsConfig cfg = Nav();
  const PadMechanics m(cfg);
  const double r = cfg.support_radius_m;
  const PadLoad ln = m.Distribute({PadContact{0.4 * r, 0, 0, 0, 2.0}});
  CHECK(ln.q[N] > ln.q[S]);
  CHECK_THAT((ln.q[N] - ln.q[S]) / Sum(ln), WithinAbs(0.4, 1e-12));
  const PadLoad lw = m.Distribute({PadContact{0, -0.3 * r, 0, 0, 2.0}});
  CHECK(lw.q[W] > lw.q[E]);
  CHECK_THAT((lw.q[E] - lw.q[W]) / Sum(lw), WithinAbs(-0.3, 1e-12));
}

TEST_CASE("unilateral supports: a lifted quadrant reads zero, statics still hold", "[tactile][mechanics]") {
  // Hand-computed three-support case, F = 2, u = (0.7, 0.1): S lifts off; statics of N, E, W give
  // N = F·0.7 = 1.4, E = F/2·(1 − 0.7 + 0.1) = 0.4, W = F/2·(1 − 0.7 − 0.1) = 0.2.
  PadLoad l;
  PadMechanics::SupportLoads(2.0, Eigen::Vector2d(0.7, 0.1), &l);
  CHECK_THAT(l.q[N], WithinAbs(1.4, 1e-15));
  CHECK_THAT(l.q[S], WithinAbs(0.0, 1e-15));
  CHECK_THAT(l.q[E], WithinAbs(0.4, 1e-15));
  CHECK_THAT(l.q[W], WithinAbs(0.2, 1e-15));
  CHECK_FALSE(l.tipped);
  // Continuity at the switch u_N = 1/2 (bilateral S reaches exactly zero there).
  PadLoad a, b;
  PadMechanics::SupportLoads(1.0, Eigen::Vector2d(0.5, 0.2), &a);
  PadMechanics::SupportLoads(1.0, Eigen::Vector2d(0.5 + 1e-12, 0.2), &b);
  for (int i = 0; i < 4; ++i) {
    CHECK_THAT(a.q[i], WithinAbs(b.q[i], 1e-11));
  }
  // Outside the support diamond the cap tips onto the edge: scaled back to |u|₁ = 1.
  const PadMechanicsConfig cfg = Nav();
  const PadLoad t = PadMechanics(cfg).Distribute({PadContact{2.0 * cfg.support_radius_m, 0, 0, 0, 1.0}});
  CHECK(t.tipped);
  CHECK_THAT(t.q[N], WithinAbs(1.0, 1e-15));
  CHECK_THAT(t.q[S] + t.q[E] + t.q[W], WithinAbs(0.0, 1e-15));
}

TEST_CASE("no negative loads under edge, partial and multi-point contact", "[tactile][mechanics]") {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> pos(-0.006, 0.006), tan_f(-1.5, 1.5), fz(0.0, 3.0);
  std::uniform_int_distribution<int> count(1, 6);
  for (const PadMechanicsConfig& cfg : {Nav(), Joy()}) {
    const PadMechanics m(cfg);
    const double r = cfg.support_radius_m;
    for (int trial = 0; trial < 2000; ++trial) {
      std::vector<PadContact> cs;
      const int n = count(gen);
      double F = 0.0, mx = 0.0, my = 0.0;
      for (int i = 0; i < n; ++i) {
        PadContact c{pos(gen), pos(gen), 0, 0, fz(gen)};
        // Every third trial: a partial contact along the pad's north edge (a box corner on the pad rim).
        if (trial % 3 == 0) {
          c.x = 0.006;
        }
        c.fx = tan_f(gen) * c.fz;
        c.fy = tan_f(gen) * c.fz;
        F += c.fz;
        mx += c.fz * c.x;
        my += c.fz * c.y;
        cs.push_back(c);
      }
      const PadLoad l = m.Distribute(cs);
      REQUIRE(l.valid);
      for (double q : l.q) {
        REQUIRE(q >= 0.0);
      }
      REQUIRE_THAT(Sum(l), WithinRel(F, 1e-12));
      // Moment balance about the centre holds exactly whenever the cap does not tip:
      // r·(N − S) = F·r·u_N with u_N the documented centre of pressure.
      if (!l.tipped && cfg.position_gain == 1.0 && F > 0.0) {
        double tx = 0, ty = 0;
        for (const PadContact& c : cs) {
          tx += c.fx;
          ty += c.fy;
        }
        const double tn = std::hypot(tx, ty);
        const double k = tn > 0 ? 2 * cfg.alpha * m.TransferredRatio(tn / F) / tn : 0.0;
        REQUIRE_THAT(l.q[N] - l.q[S], WithinAbs(mx / r + k * tx * F, 1e-9));
        REQUIRE_THAT(l.q[E] - l.q[W], WithinAbs(my / r + k * ty * F, 1e-9));
      }
    }
  }
}

TEST_CASE("implausible inputs give an invalid load", "[tactile][mechanics]") {
  const PadMechanicsConfig cfg = Nav();
  const PadMechanics m(cfg);
  const double nan = std::nan("");
  CHECK_FALSE(m.Distribute({PadContact{nan, 0, 0, 0, 1.0}}).valid);
  CHECK_FALSE(m.Distribute({PadContact{0, 0, 0, nan, 1.0}}).valid);
  CHECK_FALSE(m.Distribute({PadContact{0, 0, 0, 0, -0.5}}).valid);                             // adhesion
  CHECK_FALSE(m.Distribute({PadContact{cfg.max_contact_offset_m * 1.01, 0, 0, 0, 1}}).valid);  // off the pad
  CHECK_FALSE(m.Distribute({PadContact{0, 0, 0, 0, cfg.max_force_n * 1.01}}).valid);           // overload
  const PadLoad bad = m.Distribute({PadContact{0, 0, 0, 0, 1.0}, PadContact{0, 0, 0, 0, nan}});
  CHECK_FALSE(bad.valid);
  for (double q : bad.q) {
    CHECK(q == 0.0);
  }
  // No contact and a pure shear with no compression are valid and read nothing.
  const PadLoad none = m.Distribute({});
  CHECK(none.valid);
  CHECK(Sum(none) == 0.0);
  CHECK(Sum(m.Distribute({PadContact{0, 0, 1.0, 0, 0.0}})) == 0.0);
}
