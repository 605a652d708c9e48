#include "sim/render/image_realism.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace tb {
namespace {

uint64_t Mix(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// cv::RNG treats a zero state as "use the default", so keep states non-zero.
uint64_t NonZero(uint64_t s) { return s == 0 ? 0x853c49e6748fea9bULL : s; }

}  // namespace

uint64_t RealismNoiseSeed(uint64_t realism_seed, uint64_t trial_seed, uint64_t frame, int view) {
  uint64_t h = Mix(realism_seed);
  h = Mix(h ^ trial_seed);
  h = Mix(h ^ frame);
  h = Mix(h ^ static_cast<uint64_t>(view + 1));
  return NonZero(h);
}

ExposureDraw DrawExposure(const ImageRealism& p, uint64_t trial_seed) {
  ExposureDraw e;
  if (!p.enabled) return e;
  // A stream apart from every noise stream (frame counters never reach this tag).
  cv::RNG rng(NonZero(Mix(Mix(Mix(p.seed) ^ trial_seed) ^ 0x6578706f73757265ULL)));
  const double u_gain = rng.uniform(-1.0, 1.0), u_gamma = rng.uniform(-1.0, 1.0);
  e.gain = 1.0 + p.gain_jitter * u_gain;
  e.gamma = 1.0 + p.gamma_jitter * u_gamma;
  return e;
}

double RealismNoiseVariance(const ImageRealism& p, double signal_dn) {
  const double shot = p.full_well_e > 0 ? std::max(0.0, signal_dn) * 255.0 / p.full_well_e : 0.0;
  return shot + p.read_noise_dn * p.read_noise_dn;
}

cv::Mat ApplyImageRealism(const cv::Mat& image, const ImageRealism& p, const ExposureDraw& e, uint64_t noise_seed) {
  if (!p.enabled) return image;
  if (image.depth() != CV_8U) throw std::invalid_argument("ApplyImageRealism: expected an 8-bit image");
  ValidateImageRealism(p);
  // Tone: one 256-entry table from the 8-bit render to the signal in DN, unclipped (the sensor
  // saturates at the output step).
  cv::Mat lut(1, 256, CV_32F);
  for (int v = 0; v < 256; ++v) lut.at<float>(v) = static_cast<float>(255.0 * e.gain * std::pow(v / 255.0, e.gamma));
  cv::Mat s;
  cv::LUT(image, lut, s);
  if (p.psf_sigma_px > 0) cv::GaussianBlur(s, s, cv::Size(0, 0), p.psf_sigma_px, p.psf_sigma_px, cv::BORDER_REFLECT);
  if (p.full_well_e > 0 || p.read_noise_dn > 0) {
    // Gaussian approximation of the Poisson shot noise (exact enough above a few electrons; below,
    // the read noise dominates), plus the signal-independent read noise.
    cv::Mat n(s.size(), s.type());
    cv::RNG rng(noise_seed);
    rng.fill(n, cv::RNG::NORMAL, cv::Scalar::all(0.0), cv::Scalar::all(1.0));
    const float k = p.full_well_e > 0 ? static_cast<float>(255.0 / p.full_well_e) : 0.0f;
    const float r2 = static_cast<float>(p.read_noise_dn * p.read_noise_dn);
    const int cols = s.cols * s.channels();
    for (int y = 0; y < s.rows; ++y) {
      float* sp = s.ptr<float>(y);
      const float* np = n.ptr<float>(y);
      for (int x = 0; x < cols; ++x) sp[x] += np[x] * std::sqrt(std::max(sp[x], 0.0f) * k + r2);
    }
  }
  cv::Mat out;
  s.convertTo(out, CV_MAKETYPE(CV_8U, image.channels()));  // rounds to nearest, clips to [0, 255]
  return out;
}

}  // namespace tb
