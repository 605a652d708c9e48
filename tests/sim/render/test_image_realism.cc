// The image-realism stage (sim/render/image_realism.h): noise statistics against the closed formula,
// reproducibility, blur, exposure; and, with GL ([gl]), the simulated camera applying it.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "../sim_test_util.h"
#include "sim/render/image_realism.h"
#include "sim/render/sim_stereo_camera.h"
#include "sim/world.h"

using Catch::Matchers::Contains;

namespace {

// Only the sensor noise: no tone change, no blur.
tb::ImageRealism NoiseOnly(double full_well_e, double read_noise_dn) {
  tb::ImageRealism p;
  p.enabled = true;
  p.full_well_e = full_well_e;
  p.read_noise_dn = read_noise_dn;
  return p;
}

cv::Mat Flat(int value, cv::Size size = {640, 480}) { return cv::Mat(size, CV_8UC3, cv::Scalar::all(value)); }

// Sample mean and (unbiased) variance over every pixel and channel.
void MeanVar(const cv::Mat& img, double* mean, double* var) {
  cv::Mat f;
  img.convertTo(f, CV_64F);
  f = f.reshape(1);
  cv::Scalar m, sd;
  cv::meanStdDev(f, m, sd);
  const double n = static_cast<double>(f.total());
  *mean = m[0];
  *var = sd[0] * sd[0] * n / (n - 1);
}

}  // namespace

TEST_CASE("Realism noise on a flat image: mean and variance follow the shot + read noise formula",
          "[render][realism]") {
  // EMVA 1288's linear model: var = K * signal + read^2, K = 255 / full_well DN per electron, plus the
  // 1/12 DN^2 of rounding to integers. 921600 samples: the mean is good to ~0.004 DN, the variance to 0.15 %.
  struct Case {
    int level;
    double full_well, read;
  };
  for (const Case c : {Case{100, 3000, 2.0}, Case{200, 3000, 2.0}, Case{60, 1000, 0.0}, Case{128, 0, 2.5}}) {
    const tb::ImageRealism p = NoiseOnly(c.full_well, c.read);
    const cv::Mat out = tb::ApplyImageRealism(Flat(c.level), p, {}, 12345);
    double mean = 0, var = 0;
    MeanVar(out, &mean, &var);
    const double expect_var = (c.full_well > 0 ? c.level * 255.0 / c.full_well : 0.0) + c.read * c.read + 1.0 / 12.0;
    INFO("level " << c.level << ", full well " << c.full_well << " e-, read " << c.read << " DN: mean " << mean
                  << ", variance " << var << " (expected " << expect_var << ")");
    CHECK(tb::RealismNoiseVariance(p, c.level) + 1.0 / 12.0 == Approx(expect_var));
    CHECK(std::abs(mean - c.level) < 0.03);
    CHECK(var == Approx(expect_var).epsilon(0.015));
  }
}

TEST_CASE("Realism noise is reproducible for a seed and differs between seeds, frames and views", "[render][realism]") {
  const tb::ImageRealism p = tb::ImageRealismPreset("realistic");
  cv::Mat texture(120, 160, CV_8UC3);
  cv::RNG(7).fill(texture, cv::RNG::UNIFORM, 20, 230);
  const tb::ExposureDraw e = tb::DrawExposure(p, 99);
  const uint64_t s = tb::RealismNoiseSeed(p.seed, 99, 0, 0);
  const cv::Mat a = tb::ApplyImageRealism(texture, p, e, s);
  const cv::Mat b = tb::ApplyImageRealism(texture, p, e, s);
  CHECK(cv::norm(a, b, cv::NORM_INF) == 0.0);
  const uint64_t others[] = {tb::RealismNoiseSeed(p.seed, 98, 0, 0), tb::RealismNoiseSeed(p.seed, 99, 1, 0),
                             tb::RealismNoiseSeed(p.seed, 99, 0, 1), tb::RealismNoiseSeed(p.seed + 1, 99, 0, 0)};
  for (uint64_t o : others) {
    CHECK(o != s);
    const cv::Mat c = tb::ApplyImageRealism(texture, p, e, o);
    cv::Mat diff;
    cv::absdiff(a, c, diff);
    // Independent noise of ~3.5 DN sd: almost every sample differs.
    CHECK(cv::countNonZero(diff.reshape(1)) > 0.8 * diff.total() * 3);
  }
}

TEST_CASE("Realism blur keeps the mean brightness and lowers the contrast", "[render][realism]") {
  cv::Mat texture(240, 320, CV_8UC3);
  cv::RNG(3).fill(texture, cv::RNG::UNIFORM, 0, 256);
  tb::ImageRealism p;
  p.enabled = true;
  p.psf_sigma_px = 0.7;
  const cv::Mat out = tb::ApplyImageRealism(texture, p, {}, 1);
  double m0 = 0, v0 = 0, m1 = 0, v1 = 0;
  MeanVar(texture, &m0, &v0);
  MeanVar(out, &m1, &v1);
  INFO("mean " << m0 << " -> " << m1 << ", variance " << v0 << " -> " << v1);
  CHECK(std::abs(m1 - m0) < 0.1);  // a normalised kernel with mirrored borders moves no light
  // Independent noise through a separable kernel w keeps (sum w_i^2)^2 of its variance; w = the sampled
  // Gaussian exp(-i^2 / (2 sigma^2)), normalised, over 7 taps (|i| <= 3, as for 4 sigma each side).
  double w_sum = 0, w2_sum = 0;
  for (int i = -3; i <= 3; ++i) {
    const double w = std::exp(-i * i / (2 * 0.7 * 0.7));
    w_sum += w, w2_sum += w * w;
  }
  const double keep = std::pow(w2_sum / (w_sum * w_sum), 2);  // 0.1675
  CHECK(v1 == Approx(keep * v0 + 1.0 / 12.0).epsilon(0.03));
  // A flat image stays exactly flat.
  CHECK(cv::norm(tb::ApplyImageRealism(Flat(77), p, {}, 1), Flat(77), cv::NORM_INF) == 0.0);
}

TEST_CASE("Realism exposure: gain and gamma scale as stated, drawn per trial within their ranges",
          "[render][realism]") {
  tb::ImageRealism p;
  p.enabled = true;
  for (double g : {0.8, 1.0, 1.17}) {
    const cv::Mat out = tb::ApplyImageRealism(Flat(100), p, {g, 1.0}, 1);
    CHECK(out.at<cv::Vec3b>(10, 10)[1] == static_cast<int>(std::lround(100 * g)));
  }
  const cv::Mat sat = tb::ApplyImageRealism(Flat(240), p, {1.2, 1.0}, 1);
  CHECK(sat.at<cv::Vec3b>(0, 0)[0] == 255);  // the sensor saturates
  const cv::Mat gam = tb::ApplyImageRealism(Flat(100), p, {1.0, 1.1}, 1);
  CHECK(gam.at<cv::Vec3b>(5, 5)[2] == static_cast<int>(std::lround(255 * std::pow(100 / 255.0, 1.1))));

  p.gain_jitter = 0.2;
  p.gamma_jitter = 0.1;
  double gmin = 10, gmax = 0, cmin = 10, cmax = 0, sum = 0;
  const int n = 400;
  for (int t = 0; t < n; ++t) {
    const tb::ExposureDraw e = tb::DrawExposure(p, static_cast<uint64_t>(t));
    const tb::ExposureDraw again = tb::DrawExposure(p, static_cast<uint64_t>(t));
    CHECK(e.gain == again.gain);
    CHECK(e.gamma == again.gamma);
    gmin = std::min(gmin, e.gain), gmax = std::max(gmax, e.gain);
    cmin = std::min(cmin, e.gamma), cmax = std::max(cmax, e.gamma);
    sum += e.gain;
  }
  INFO("gain in [" << gmin << ", " << gmax << "], gamma in [" << cmin << ", " << cmax << "], mean gain " << sum / n);
  CHECK(gmin >= 0.8);
  CHECK(gmax <= 1.2);
  CHECK(gmin < 0.82);  // uniform over the range: 400 draws reach both ends
  CHECK(gmax > 1.18);
  CHECK(cmin >= 0.9);
  CHECK(cmax <= 1.1);
  CHECK(std::abs(sum / n - 1.0) < 0.02);  // sd of the mean: 0.2 / sqrt(3 * 400) = 0.006
  // Off: no draw, and the image passes unchanged.
  const tb::ImageRealism off;
  CHECK(tb::DrawExposure(off, 5).gain == 1.0);
  const cv::Mat img = Flat(42);
  CHECK(tb::ApplyImageRealism(img, off, {1.3, 0.5}, 1).data == img.data);
}

TEST_CASE("Realism parameters out of range are refused, naming the field", "[render][realism]") {
  tb::ImageRealism p = tb::ImageRealismPreset("realistic");
  p.read_noise_dn = -1;
  CHECK_THROWS_WITH(tb::ValidateImageRealism(p), Contains("realism.read_noise_dn") && Contains("got -1"));
  p = tb::ImageRealismPreset("realistic");
  p.gain_jitter = 1.5;
  CHECK_THROWS_WITH(tb::ValidateImageRealism(p), Contains("realism.gain_jitter"));
  p = tb::ImageRealismPreset("realistic");
  p.full_well_e = 3;
  CHECK_THROWS_WITH(tb::ValidateImageRealism(p), Contains("realism.full_well_e"));
  CHECK_THROWS_WITH(tb::ImageRealismPreset("photoreal"), Contains("clean or realistic") && Contains("photoreal"));
  CHECK_FALSE(tb::ImageRealismPreset("clean").enabled);
  // Command-line form: KEY=VALUE over a preset.
  tb::ImageRealism q = tb::ImageRealismPreset("realistic");
  tb::SetImageRealismField(&q, "shadows", "false");
  tb::SetImageRealismField(&q, "read_noise_dn", "3.5");
  tb::SetImageRealismField(&q, "seed", "12");
  CHECK_FALSE(q.shadows);
  CHECK(q.read_noise_dn == 3.5);
  CHECK(q.seed == 12);
  CHECK(q.psf_sigma_px == tb::ImageRealismPreset("realistic").psf_sigma_px);
  CHECK_THROWS_WITH(tb::SetImageRealismField(&q, "noise", "1"), Contains("unknown key 'noise'"));
  CHECK_THROWS_WITH(tb::SetImageRealismField(&q, "psf_sigma_px", "0.7px"),
                    Contains("realism.psf_sigma_px: expected a number, got '0.7px'"));
  CHECK_THROWS_WITH(tb::SetImageRealismField(&q, "shadows", "yes"),
                    Contains("realism.shadows: expected true or false"));
  CHECK_THROWS_AS(tb::ApplyImageRealism(cv::Mat(4, 4, CV_32FC1, 0.5f), tb::ImageRealismPreset("realistic"), {}, 1),
                  std::invalid_argument);
}

TEST_CASE("SimStereoCamera: realism off keeps the render, on adds the stated noise reproducibly", "[render][gl]") {
  auto world = tb::SimWorld::Load(tb::testing::ScenePath("cup.xml"));
  tb::SimStereoCamera clean(*world);
  REQUIRE(clean.Configure().ok());
  REQUIRE(clean.Activate().ok());
  tb::SimStereoCameraOptions o;
  o.realism = NoiseOnly(3000, 2.0);  // noise only, so the clean render is the noise-free signal
  tb::SimStereoCamera noisy(*world, o);
  REQUIRE(noisy.Configure().ok());
  REQUIRE(noisy.Activate().ok());
  CHECK(noisy.options().render.shadows == false);
  world->Forward();

  // Off (the default): exactly the renderer's image.
  const tb::Result<tb::StereoFrame> c = clean.Capture();
  REQUIRE(c.ok());
  const tb::RenderedView v = clean.renderer()->Render(world->data(), clean.left_camera_id(), tb::kRenderColor);
  CHECK(cv::norm(c.value.left, v.bgr, cv::NORM_INF) == 0.0);

  noisy.ReseedRealism(7);
  const tb::Result<tb::StereoFrame> a = noisy.Capture();
  const tb::Result<tb::StereoFrame> a2 = noisy.Capture();  // frame 1: new noise
  noisy.ReseedRealism(7);
  const tb::Result<tb::StereoFrame> b = noisy.Capture();  // frame 0 again
  REQUIRE(a.ok());
  REQUIRE(a2.ok());
  REQUIRE(b.ok());
  CHECK(cv::norm(a.value.left, b.value.left, cv::NORM_INF) == 0.0);
  CHECK(cv::norm(a.value.right, b.value.right, cv::NORM_INF) == 0.0);
  CHECK(cv::norm(a.value.left, a2.value.left, cv::NORM_L1) > 0.0);
  // Noise minus clean: zero mean, variance = the formula at each clean pixel (unclipped pixels only).
  cv::Mat sig, out;
  c.value.left.convertTo(sig, CV_64F);
  a.value.left.convertTo(out, CV_64F);
  sig = sig.reshape(1);
  out = out.reshape(1);
  double sum = 0, sum2 = 0, expect = 0;
  long n = 0;
  for (int y = 0; y < sig.rows; ++y) {
    for (int x = 0; x < sig.cols; ++x) {
      const double s = sig.at<double>(y, x);
      if (s < 15 || s > 240) continue;  // 3.5+ sd from the clip limits
      const double d = out.at<double>(y, x) - s;
      sum += d, sum2 += d * d, ++n;
      expect += tb::RealismNoiseVariance(o.realism, s) + 1.0 / 12.0;
    }
  }
  REQUIRE(n > 100000);
  INFO("n " << n << ", mean " << sum / n << ", variance " << sum2 / n << " (expected " << expect / n << ")");
  CHECK(std::abs(sum / n) < 0.05);
  CHECK(sum2 / n == Approx(expect / n).epsilon(0.03));
  // The truth stays clean, and the realistic preset turns on shadows and MSAA for the colour images.
  tb::SimStereoCameraOptions r;
  r.realism = tb::ImageRealismPreset("realistic");
  tb::SimStereoCamera real(*world, r);
  CHECK(real.options().render.shadows);
  CHECK(real.options().render.msaa_samples == 4);
  REQUIRE(real.Configure().ok());
  REQUIRE(real.Activate().ok());
  const tb::Result<tb::StereoTruth> t0 = clean.RenderTruth(), t1 = real.RenderTruth();
  REQUIRE(t0.ok());
  REQUIRE(t1.ok());
  CHECK(cv::norm(t0.value.geom_left, t1.value.geom_left, cv::NORM_INF) == 0.0);
  const tb::Result<tb::StereoFrame> rf = real.Capture();
  REQUIRE(rf.ok());
  CHECK(rf.value.left.type() == CV_8UC3);
  CHECK(rf.value.left.size() == c.value.left.size());
  // A bad value is refused at construction, naming the field and the model.
  tb::SimStereoCameraOptions bad;
  bad.realism = tb::ImageRealismPreset("realistic");
  bad.realism.psf_sigma_px = -0.5;
  CHECK_THROWS_WITH(tb::SimStereoCamera(*world, bad), Contains("cup.xml") && Contains("realism.psf_sigma_px"));
}
