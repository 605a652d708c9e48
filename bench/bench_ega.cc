// bench_ega: EGA hypothesis generation time against the number of primitives N, on one core.
//
// Scenes are synthetic (no rendering): contours of 3D edge primitives 8 mm apart, each contour one
// large group, small groups = a primitive and its neighbours along the contour, 0.5 mm / 1° noise.
//   "3obj": the paper's 3-object scene as contours of our box, cup and bottle (482 primitives, the
//           count behind Table II's 927,368 = 8·C(482, 2) ungrouped hypotheses);
//   N = 100 … 5000: random line and circle contours in the working area.
// Reported per scene: all pairs (Generate into a reused set = warm; into a fresh set = cold, with
// its page faults; Count = generation without storage), then grouped (gr, gr+pl+col).
// Usage: bench_ega [--quick]   (--quick: N <= 1000 and fewer repeats)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "algorithms/grasping/ega_filters.h"

namespace {

using Eigen::Vector3d;
using tb::GraspPrimitive;

struct Scene {
  std::vector<GraspPrimitive> primitives;
  tb::SmallGroups small;
};

class SceneBuilder {
 public:
  explicit SceneBuilder(unsigned seed) : rng_(seed) {}

  // A contour X(s) with tangent X'(s), s in [0, length], one primitive every `spacing`.
  template <class Curve>
  void AddContour(const Curve& curve, double length, double spacing, const Vector3d& inside, const Vector3d& outside) {
    const int count = std::max(1, static_cast<int>(std::floor(length / spacing)));
    const int first = static_cast<int>(scene_.primitives.size());
    for (int k = 0; k < count; ++k) {
      const double s = (k + 0.5) * length / count;
      Vector3d X, t;
      curve(s, &X, &t);
      GraspPrimitive p;
      p.X = X + 0.0005 * Gauss3();
      p.t = (t.normalized() + 0.017 * Gauss3()).normalized();
      p.colour = {inside, inside, outside};
      p.group = group_;
      p.id = static_cast<int>(scene_.primitives.size());
      scene_.primitives.push_back(p);
    }
    for (int k = 0; k < count; ++k) {
      std::vector<int> g;
      if (k > 0) g.push_back(first + k - 1);
      if (k + 1 < count) g.push_back(first + k + 1);
      scene_.small.push_back(g);
    }
    ++group_;
  }
  void AddLine(const Vector3d& a, const Vector3d& b, double spacing, const Vector3d& in, const Vector3d& out) {
    AddContour(
        [&](double s, Vector3d* X, Vector3d* t) {
          *X = a + s * (b - a).normalized();
          *t = b - a;
        },
        (b - a).norm(), spacing, in, out);
  }
  // Arc of a horizontal circle (centre c, radius r) from angle a0 to a1.
  void AddArc(const Vector3d& c, double r, double a0, double a1, double spacing, const Vector3d& in,
              const Vector3d& out) {
    AddContour(
        [&](double s, Vector3d* X, Vector3d* t) {
          const double a = a0 + s / r;
          *X = c + r * Vector3d(std::cos(a), std::sin(a), 0);
          *t = Vector3d(-std::sin(a), std::cos(a), 0);
        },
        r * (a1 - a0), spacing, in, out);
  }
  Vector3d Gauss3() { return Vector3d(gauss_(rng_), gauss_(rng_), gauss_(rng_)); }
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  Scene& scene() { return scene_; }

 private:
  std::mt19937 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  Scene scene_;
  int group_ = 0;
};

// Box 60 × 90 × 120 at (−0.115, 0.03), cup Ø 80 × 95 at (0, −0.03), bottle Ø 65 × 222 at (0.115, 0.03),
// seen from (0, −0.6, 0.6): the visible outline and rims, contours cut into groups of <= 16.
Scene ThreeObjectScene() {
  SceneBuilder b(7);
  const double sp = 0.008, pi = 3.14159265358979;
  const Vector3d green(0.2, 0.6, 0.25), blue(0.15, 0.3, 0.8), cream(0.9, 0.85, 0.7), red(0.8, 0.1, 0.1),
      wood(0.6, 0.45, 0.3);
  // Box: top face (4 edges), the two front verticals, the front bottom edge.
  const double bx = -0.115, by = 0.03, hx = 0.03, hy = 0.045, hz = 0.12;
  const Vector3d c000(bx - hx, by - hy, 0), c100(bx + hx, by - hy, 0), c010(bx - hx, by + hy, 0),
      c110(bx + hx, by + hy, 0);
  const Vector3d up(0, 0, hz);
  for (const auto& e : std::vector<std::pair<Vector3d, Vector3d>>{{c000 + up, c100 + up},
                                                                  {c100 + up, c110 + up},
                                                                  {c110 + up, c010 + up},
                                                                  {c010 + up, c000 + up},
                                                                  {c000, c000 + up},
                                                                  {c100, c100 + up},
                                                                  {c000, c100}}) {
    b.AddLine(e.first, e.second, sp, green, wood);
  }
  // Cup: outer and inner rim (4 arcs each), the bottom front half, the two silhouette lines.
  const Vector3d cup(0, -0.03, 0);
  for (int q = 0; q < 4; ++q) {
    b.AddArc(cup + Vector3d(0, 0, 0.095), 0.040, q * pi / 2, (q + 1) * pi / 2, sp, blue, wood);
    b.AddArc(cup + Vector3d(0, 0, 0.095), 0.036, q * pi / 2, (q + 1) * pi / 2, sp, blue, blue);
  }
  for (int q = 0; q < 2; ++q) b.AddArc(cup, 0.040, pi + q * pi / 2, pi + (q + 1) * pi / 2, sp, blue, wood);
  b.AddLine(cup + Vector3d(-0.04, 0, 0), cup + Vector3d(-0.04, 0, 0.095), sp, blue, wood);
  b.AddLine(cup + Vector3d(0.04, 0, 0), cup + Vector3d(0.04, 0, 0.095), sp, blue, wood);
  // Bottle: body silhouettes, body bottom and top rims, label edges, neck and cap.
  const Vector3d bot(0.115, 0.03, 0);
  for (double side : {-0.0325, 0.0325}) {
    b.AddLine(bot + Vector3d(side, 0, 0), bot + Vector3d(side, 0, 0.075), sp, green, wood);
    b.AddLine(bot + Vector3d(side, 0, 0.075), bot + Vector3d(side, 0, 0.15), sp, cream, wood);
  }
  for (double z : {0.0, 0.05, 0.11, 0.15}) {
    for (int q = 0; q < 2; ++q) {
      b.AddArc(bot + Vector3d(0, 0, z), 0.0325, pi + q * pi / 2, pi + (q + 1) * pi / 2, sp, green, cream);
    }
  }
  for (double side : {-0.013, 0.013})
    b.AddLine(bot + Vector3d(side, 0, 0.17), bot + Vector3d(side, 0, 0.21), sp, green, wood);
  b.AddArc(bot + Vector3d(0, 0, 0.222), 0.013, 0, 2 * pi, sp, red, wood);
  // Texture/background primitives that no contour claims: singletons, never in a large group.
  Scene& s = b.scene();
  while (s.primitives.size() < 482) {
    GraspPrimitive p;
    p.X = Vector3d(b.Uniform(-0.25, 0.25), b.Uniform(-0.25, 0.25), 0.0);
    p.t = Vector3d(b.Uniform(-1, 1), b.Uniform(-1, 1), 0).normalized();
    p.colour = {wood, wood, wood};
    p.group = 100000 + static_cast<int>(s.primitives.size());
    p.id = static_cast<int>(s.primitives.size());
    s.primitives.push_back(p);
    s.small.emplace_back();
  }
  s.primitives.resize(482);
  s.small.resize(482);
  return s;
}

// Random line / circle contours of 16 primitives in the working area until there are n.
Scene RandomScene(int n, unsigned seed) {
  SceneBuilder b(seed);
  const double sp = 0.008;
  while (static_cast<int>(b.scene().primitives.size()) < n) {
    const Vector3d col(b.Uniform(0, 1), b.Uniform(0, 1), b.Uniform(0, 1)), bg(0.6, 0.45, 0.3);
    const Vector3d a(b.Uniform(-0.2, 0.2), b.Uniform(-0.2, 0.2), b.Uniform(0, 0.2));
    if (b.Uniform(0, 1) < 0.5) {
      const Vector3d dir = b.Gauss3().normalized();
      b.AddLine(a, a + 16 * sp * dir, sp, col, bg);
    } else {
      const double r = b.Uniform(0.03, 0.06), a0 = b.Uniform(0, 6.28);
      b.AddArc(a, r, a0, a0 + 16 * sp / r, sp, col, bg);
    }
  }
  Scene& s = b.scene();
  s.primitives.resize(n);
  s.small.resize(n);
  for (auto& g : s.small) g.erase(std::remove_if(g.begin(), g.end(), [n](int m) { return m >= n; }), g.end());
  return s;
}

double Ms(std::chrono::steady_clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

template <class F>
double MedianMs(int repeats, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(Ms(std::chrono::steady_clock::now() - t0));
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

void Bench(const char* name, Scene scene, bool quick) {
  tb::MarkLargeGroups(&scene.primitives, 5);
  const tb::HypothesisGenerator gen;
  const auto& P = scene.primitives;
  const std::int64_t n = static_cast<std::int64_t>(P.size());
  const std::int64_t pairs = n * (n - 1) / 2;
  const int reps = quick ? 3 : (pairs > 2000000 ? 3 : 9);
  const tb::FilterMode none{}, gr{true, false, false}, grplcol{true, true, true};

  // All pairs.
  double warm = -1, cold = -1;
  std::int64_t hyps = 0;
  const double bytes = 8.0 * pairs * sizeof(tb::GraspHypothesis);
  if (bytes < 1.2e9) {  // materialise up to ~1 GB; larger sets are only counted
    tb::HypothesisSet set;
    gen.Generate(P, none, &set);  // first call sizes the buffer
    hyps = set.counts.hypotheses;
    warm = MedianMs(reps, [&] { gen.Generate(P, none, &set); });
    cold = MedianMs(bytes > 2e8 ? 1 : std::min(reps, 3), [&] {
      tb::HypothesisSet fresh;
      gen.Generate(P, none, &fresh);
    });
  }
  tb::GenerationCounts c;
  const double count = MedianMs(reps, [&] { c = gen.Count(P, none); });
  if (hyps == 0) hyps = c.hypotheses;
  // Grouped.
  tb::GenerationCounts cg, cgr;
  tb::HypothesisSet gset;
  const double tg = MedianMs(reps, [&] { gen.Generate(P, gr, &gset, scene.small); });
  cg = gset.counts;
  const double tgr = MedianMs(reps, [&] { gen.Generate(P, grplcol, &gset, scene.small); });
  cgr = gset.counts;
  auto opt = [](double v) {
    static char buf[32];
    if (v < 0) return std::string("     -");
    std::snprintf(buf, sizeof buf, "%8.2f", v);
    return std::string(buf);
  };
  std::printf("%-6s %6lld %9lld %9lld %7lld | %s %s %8.2f %6.0f | %4lld %6lld %8.2f | %6lld %8.2f\n", name,
              static_cast<long long>(n), static_cast<long long>(pairs), static_cast<long long>(hyps),
              static_cast<long long>(c.pairs_degenerate), opt(warm).c_str(), opt(cold).c_str(), count,
              1e6 * (warm > 0 ? warm : count) / static_cast<double>(pairs), static_cast<long long>(cg.groups),
              static_cast<long long>(cg.hypotheses), tg, static_cast<long long>(cgr.hypotheses), tgr);
}

void TableTwo(const Scene& scene0) {
  Scene scene = scene0;
  tb::MarkLargeGroups(&scene.primitives, 5);
  const tb::HypothesisGenerator gen;
  std::printf("\nTable II analogue, synthetic 3-object scene (482 primitives; min large group 5):\n");
  std::printf("%-10s %10s %10s %10s %10s %10s\n", "mode", "hypoth.", "emitted", "examined", "degen.", "rejected");
  const char* names[] = {"none", "pl", "col", "pl+col", "gr", "gr+pl", "gr+col", "gr+pl+col"};
  for (const char* m : names) {
    const tb::GenerationCounts c = gen.Count(scene.primitives, tb::ParseFilterMode(m), scene.small);
    std::printf("%-10s %10lld %10lld %10lld %10lld %10lld\n", m, static_cast<long long>(c.hypotheses),
                static_cast<long long>(c.pairs_emitted), static_cast<long long>(c.pairs_examined),
                static_cast<long long>(c.pairs_degenerate), static_cast<long long>(c.pairs_rejected));
  }
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  std::printf("sizeof(GraspHypothesis) = %zu bytes; times are medians in ms, one thread\n",
              sizeof(tb::GraspHypothesis));
  std::printf("%-6s %6s %9s %9s %7s | %8s %8s %8s %6s | %4s %6s %8s | %6s %8s\n", "scene", "N", "pairs", "hypoth",
              "degen", "warm", "cold", "count", "ns/pr", "grps", "gr-hyp", "gr ms", "gpc-hy", "gpc ms");
  const Scene three = ThreeObjectScene();
  Bench("3obj", three, quick);
  for (int n : {100, 200, 500, 1000, 2000, 5000}) {
    if (quick && n > 1000) break;
    Bench("rand", RandomScene(n, 1000 + n), quick);
  }
  TableTwo(three);
  return 0;
}
