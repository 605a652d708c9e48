#include "algorithms/perception/local_signal.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace tb {
namespace {

constexpr double kSqrt2Pi = 2.5066282746310002;

// Sampled 1D correlation kernels for smoothing, first and second derivative of G_σ. Each is
// normalised on the discrete grid so that it is exact on constants, ramps and parabolas respectively
// (sum g = 1; sum k·d1 = 1; sum d2 = 0 and sum k²/2·d2 = 1). Correlation, not convolution: that is
// what sepFilter2D applies, hence d1(k) ∝ +k·g(k).
void MakeKernels(double sigma, cv::Mat* g, cv::Mat* d1, cv::Mat* d2) {
  const int r = KernelRadius(sigma);
  const int n = 2 * r + 1;
  *g = cv::Mat(n, 1, CV_32F);
  *d1 = cv::Mat(n, 1, CV_32F);
  *d2 = cv::Mat(n, 1, CV_32F);
  double sum_g = 0, mean_d2 = 0;
  std::vector<double> gv(n), d1v(n), d2v(n);
  for (int i = 0; i < n; ++i) {
    const double k = i - r;
    gv[i] = std::exp(-k * k / (2 * sigma * sigma));
    d1v[i] = k * gv[i];
    d2v[i] = (k * k - sigma * sigma) * gv[i];
    sum_g += gv[i];
    mean_d2 += d2v[i] / n;
  }
  double m1 = 0, m2 = 0;
  for (int i = 0; i < n; ++i) {
    const double k = i - r;
    d2v[i] -= mean_d2;
    m1 += k * d1v[i];
    m2 += 0.5 * k * k * d2v[i];
  }
  for (int i = 0; i < n; ++i) {
    g->at<float>(i) = static_cast<float>(gv[i] / sum_g);
    d1->at<float>(i) = static_cast<float>(d1v[i] / m1);
    d2->at<float>(i) = static_cast<float>(d2v[i] / m2);
  }
}

}  // namespace

double DopPeakFrequency(double s1, double s2) { return std::log(s2 / s1) / (2 * M_PI * (s2 - s1)); }

double GaussianDerivativePeakFrequency(double sigma) { return 1.0 / (2 * M_PI * sigma); }

double SigmaForDopScale(double s1) { return s1 / std::log(2.0); }

int KernelRadius(double sigma) { return static_cast<int>(std::ceil(3.0 * sigma - 1e-9)); }

cv::Mat ToIntensity(const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("ToIntensity: image is empty (expected CV_8UC3 BGR or CV_8UC1)");
  cv::Mat grey;
  if (image.type() == CV_8UC3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else if (image.type() == CV_8UC1) {
    grey = image;
  } else {
    throw std::invalid_argument("ToIntensity: image type " + std::to_string(image.type()) +
                                " not supported (expected CV_8UC3 BGR or CV_8UC1)");
  }
  cv::Mat out;
  grey.convertTo(out, CV_32F, 1.0 / 255.0);
  return out;
}

LocalSignal ComputeLocalSignal(const cv::Mat& intensity, double sigma, double even_weight) {
  LocalSignal s;
  cv::Mat scratch;
  ComputeLocalSignal(intensity, sigma, even_weight, &s, &scratch);
  return s;
}

void ComputeLocalSignal(const cv::Mat& intensity, double sigma, double even_weight, LocalSignal* out,
                        cv::Mat* scratch) {
  if (intensity.empty() || intensity.type() != CV_32FC1) {
    throw std::invalid_argument("ComputeLocalSignal: intensity must be a non-empty CV_32FC1 image");
  }
  if (!(sigma > 0.3) || !(even_weight > 0)) {
    std::ostringstream os;
    os << "ComputeLocalSignal: sigma must be > 0.3 px and even_weight > 0 (got sigma=" << sigma
       << ", even_weight=" << even_weight << ")";
    throw std::invalid_argument(os.str());
  }
  cv::Mat g, d1, d2;
  MakeKernels(sigma, &g, &d1, &d2);
  const double odd_scale = kSqrt2Pi * sigma;
  const double even_scale = -kSqrt2Pi * even_weight * sigma * sigma;
  d1 *= odd_scale;
  d2 *= even_scale;

  LocalSignal& s = *out;
  const cv::Size size = intensity.size();
  for (cv::Mat* m : {&s.odd_x, &s.odd_y, &s.even, &s.amplitude, scratch}) m->create(size, CV_32F);
  const int border = cv::BORDER_REFLECT_101;
  cv::sepFilter2D(intensity, s.odd_x, CV_32F, d1, g, cv::Point(-1, -1), 0, border);
  cv::sepFilter2D(intensity, s.odd_y, CV_32F, g, d1, cv::Point(-1, -1), 0, border);
  cv::sepFilter2D(intensity, s.even, CV_32F, d2, g, cv::Point(-1, -1), 0, border);
  cv::sepFilter2D(intensity, *scratch, CV_32F, g, d2, cv::Point(-1, -1), 0, border);
  for (int y = 0; y < size.height; ++y) {
    float* e = s.even.ptr<float>(y);
    const float* eyy = scratch->ptr<float>(y);
    const float* ox = s.odd_x.ptr<float>(y);
    const float* oy = s.odd_y.ptr<float>(y);
    float* m = s.amplitude.ptr<float>(y);
    for (int x = 0; x < size.width; ++x) {
      e[x] += eyy[x];
      m[x] = std::sqrt(e[x] * e[x] + ox[x] * ox[x] + oy[x] * oy[x]);
    }
  }
}

}  // namespace tb
