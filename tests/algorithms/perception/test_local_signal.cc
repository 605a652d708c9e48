#include <cmath>

#include <catch2/catch.hpp>

#include "algorithms/perception/local_signal.h"

namespace tb {
namespace {

// Spec 3 §2.1 eq. 2 / §12: f_p = ln 2 / (2π s1) = 0.1103, 0.0551, 0.0276 cycles/px.
TEST_CASE("DOP peak frequencies match the paper's Table 1", "[perception][local_signal]") {
  CHECK(DopPeakFrequency(1, 2) == Approx(0.1103).margin(1e-3));
  CHECK(DopPeakFrequency(2, 4) == Approx(0.0551).margin(1e-3));
  CHECK(DopPeakFrequency(4, 8) == Approx(0.0276).margin(1e-3));
  for (double s1 : {1.0, 2.0, 4.0})
    CHECK(GaussianDerivativePeakFrequency(SigmaForDopScale(s1)) == Approx(DopPeakFrequency(s1, 2 * s1)).epsilon(1e-12));
  CHECK(2 * KernelRadius(SigmaForDopScale(1)) + 1 == 11);  // Table 1: 11 taps at scale 1
}

// Measured frequency response of the odd filter: |o| on a vertical sinusoid of frequency f, sampled
// in the image centre. Its maximum over f must sit at [P]'s peak frequency.
TEST_CASE("The odd filter's measured response peaks at f_p", "[perception][local_signal]") {
  const double s1 = GENERATE(1.0, 2.0);
  const double sigma = SigmaForDopScale(s1);
  const double fp = DopPeakFrequency(s1, 2 * s1);
  double best_f = 0, best_a = -1;
  for (double f = 0.3 * fp; f <= 2.5 * fp; f += 0.01 * fp) {
    cv::Mat img(64, 256, CV_32F);
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x)
        img.at<float>(y, x) = static_cast<float>(0.5 + 0.4 * std::sin(2 * M_PI * f * x));
    const LocalSignal s = ComputeLocalSignal(img, sigma);
    double a = 0;  // peak |o| over one period in the middle row
    for (int x = 100; x < 156; ++x) a = std::max(a, std::abs(static_cast<double>(s.odd_x.at<float>(32, x))));
    if (a > best_a) {
      best_a = a;
      best_f = f;
    }
  }
  CHECK(best_f == Approx(fp).epsilon(0.06));
}

TEST_CASE("Step edge: amplitude equals the contrast, phase is ±π/2 at the centre", "[perception][local_signal]") {
  // Vertical step between columns 31 and 32 (edge at x = 31.5), dark (0.2) on the left, bright (0.8) right.
  cv::Mat img(64, 64, CV_32F);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) img.at<float>(y, x) = x < 32 ? 0.2f : 0.8f;
  const LocalSignal s = ComputeLocalSignal(img, SigmaForDopScale(1));
  // Midway between the two centre columns: mean of the two samples.
  const double ox = 0.5 * (s.odd_x.at<float>(32, 31) + s.odd_x.at<float>(32, 32));
  const double e = 0.5 * (s.even.at<float>(32, 31) + s.even.at<float>(32, 32));
  CHECK(ox == Approx(0.6).epsilon(0.05));  // contrast 0.6
  CHECK(std::abs(e) < 0.02);
  CHECK(std::atan2(std::abs(ox), e) == Approx(M_PI / 2).margin(0.05));
  // Amplitude is largest at the edge.
  const float m_c = s.amplitude.at<float>(32, 31);
  for (int x = 20; x < 44; ++x) {
    if (x == 31 || x == 32) continue;
    CHECK(s.amplitude.at<float>(32, x) <= m_c + 1e-6f);
  }
}

TEST_CASE("Thin lines: even response has the sign of the line contrast", "[perception][local_signal]") {
  const float fg = GENERATE(0.9f, 0.1f);
  cv::Mat img(64, 64, CV_32F, cv::Scalar(0.5));
  img.col(32).setTo(fg);
  const LocalSignal s = ComputeLocalSignal(img, SigmaForDopScale(1));
  const double e = s.even.at<float>(32, 32), ox = s.odd_x.at<float>(32, 32);
  const double phase = std::atan2(std::abs(ox), e);  // 0 bright line, π dark line
  if (fg > 0.5f) {
    CHECK(phase == Approx(0.0).margin(0.05));
  } else {
    CHECK(phase == Approx(M_PI).margin(0.05));
  }
}

TEST_CASE("Local signal rejects bad input", "[perception][local_signal]") {
  CHECK_THROWS_AS(ComputeLocalSignal(cv::Mat(), 1.4), std::invalid_argument);
  CHECK_THROWS_AS(ComputeLocalSignal(cv::Mat(8, 8, CV_8U), 1.4), std::invalid_argument);
  CHECK_THROWS_AS(ComputeLocalSignal(cv::Mat(8, 8, CV_32F), -1.0), std::invalid_argument);
  CHECK_THROWS_AS(ToIntensity(cv::Mat(8, 8, CV_16UC3)), std::invalid_argument);
}

}  // namespace
}  // namespace tb
