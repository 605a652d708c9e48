// Pixel-wise local signal analysis (docs/primitives_stereo.md §Filter): local amplitude, orientation and
// phase of an intensity image at one scale.
//
// [P]'s filter is the monogenic DOP triplet (a radial band-pass plus its two Riesz transforms).
// Its kernels are not separable, so it costs two FFTs or three dense 11x11+ filter2D calls. We use the
// documented equivalent the brief allows (README "Decisions", D1): a Gaussian-derivative
// quasi-quadrature pair with the same structure as the monogenic signal,
//   odd  (vector, "Riesz" part)  o = sqrt(2π) · σ  · ∇(G_σ * I)        (two channels)
//   even (scalar, isotropic)     e = −sqrt(2π) · κ σ² · Δ(G_σ * I)
// On i1D signals Δ equals the second derivative across the edge, so (e, |o|) is the classic
// first/second-derivative quadrature pair; the Riesz part is exactly the Riesz transform of a radial
// band-pass with spectrum |u| exp(−2π²σ²|u|²), whose peak frequency is 1/(2πσ). Choosing σ = s1 / ln 2
// puts that peak at [P]'s f_p = ln 2 / (2π s1) (0.1103, 0.0551, 0.0276 cycles/px for s1 = 1, 2, 4).
// All filters are separable (4 sepFilter2D calls), taps = 2·ceil(3σ)+1 = 11 at scale 1 (Table 1: 11).
//
// Normalisation: with I in [0, 1], an ideal step edge of contrast C gives |o| = C at its centre, so
// the amplitude m = sqrt(e² + |o|²) is in intensity units. κ (even_weight) must be in (1/√3, 1] for
// the amplitude to peak on the centre of both step edges and thin lines; κ = 1 is the default.
//
// Outputs (from the filter responses; see primitive2d.h for the sign conventions of θ and ϕ):
//   amplitude m = sqrt(e² + o_x² + o_y²)
//   the normal of the structure is ν = atan2(o_y, o_x) (mod π), the edge tangent is θ = ν + π/2
//   phase ϕ = sign(o · n) · atan2(|o|, e), with n the canonical normal of θ (primitive2d.h)
#pragma once

#include <opencv2/core.hpp>

namespace tb {

struct LocalSignal {
  cv::Mat even;       // CV_32F, e
  cv::Mat odd_x;      // CV_32F, o_x
  cv::Mat odd_y;      // CV_32F, o_y
  cv::Mat amplitude;  // CV_32F, m = sqrt(e² + o_x² + o_y²), intensity units
};

// Peak frequency (cycles/px) of [P]'s DOP band-pass with scales s1 < s2 ([P] eq. 1).
double DopPeakFrequency(double s1, double s2);
// Peak frequency (cycles/px) of our odd (Gaussian-gradient) filter of width sigma: 1 / (2π σ).
double GaussianDerivativePeakFrequency(double sigma);
// σ that makes the odd filter peak where the DOP filter (s1, 2 s1) peaks: s1 / ln 2.
double SigmaForDopScale(double s1);
// Kernel half-width in pixels used for a given σ: ceil(3σ).
int KernelRadius(double sigma);

// BGR 8-bit (CV_8UC3) or grey 8-bit (CV_8UC1) image to CV_32F intensity in [0, 1]
// (BGR: OpenCV's Rec.601 luma weights). Throws std::invalid_argument on another type or an empty image.
cv::Mat ToIntensity(const cv::Mat& image);

// Filters a CV_32F intensity image. sigma > 0.3 px, even_weight κ > 0. Borders: BORDER_REFLECT_101.
// Throws std::invalid_argument on a wrong type, an empty image or bad parameters.
LocalSignal ComputeLocalSignal(const cv::Mat& intensity, double sigma, double even_weight = 1.0);
// Same, writing into *out and reusing its buffers when the size matches (no allocation per frame;
// page faults on fresh buffers cost more than the filtering on the project's VMs).
// *scratch is a work buffer of the same kind.
void ComputeLocalSignal(const cv::Mat& intensity, double sigma, double even_weight, LocalSignal* out, cv::Mat* scratch);

}  // namespace tb
