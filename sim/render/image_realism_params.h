// Parameters of the simulated camera's image-realism stage (sim/render/image_realism.h applies them).
//
// Header only and free of OpenCV/MuJoCo, so that scenario files (campaign/campaign_spec.h) can carry it.
// Default: OFF (enabled = false): images are exactly what the renderer drew, as before this stage
// existed. ImageRealismPreset("realistic") gives the documented camera of docs/realistic_renders.md.
//
// Image formation, in this order (DN = 8-bit digital numbers, 0..255):
//   render (optional shadows, optional MSAA anti-aliasing)
//   -> tone:     S = 255 * gain * (I / 255)^gamma       light / exposure of the trial
//   -> optics:   S = GaussianBlur(S, psf_sigma_px)      lens point-spread function
//   -> sensor:   S += N(0, 1) * sqrt(S * 255 / full_well_e + read_noise_dn^2)   shot + read noise
//   -> output:   round and clip to [0, 255]
// gain = 1 + U(-gain_jitter, +gain_jitter) and gamma = 1 + U(-gamma_jitter, +gamma_jitter), drawn once
// per trial (SimStereoCamera::ReseedRealism) and shared by both views (the light is the scene's).
// Noise is drawn per frame and per view from (seed, frame counter, view), so a run is reproducible.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace tb {

struct ImageRealism {
  bool enabled = false;        // false = the clean render, nothing below is applied
  bool shadows = false;        // render shadows from the scene's shadow-casting lights
  int msaa_samples = 0;        // render with this many MSAA samples (anti-aliasing); 0 = none
  double gain_jitter = 0.0;    // half-range of the relative exposure gain per trial (0.2 = ±20 %)
  double gamma_jitter = 0.0;   // half-range of the tone exponent per trial (0.1: gamma in [0.9, 1.1])
  double psf_sigma_px = 0.0;   // Gaussian PSF sigma in pixels; 0 = none
  double full_well_e = 0.0;    // electrons that fill 255 DN at the working gain; 0 = no shot noise
  double read_noise_dn = 0.0;  // temporal dark ("read") noise, DN standard deviation
  uint64_t seed = 0;           // mixed with the trial seed; change it for a different noise realisation
};

// "clean" (the default, off) or "realistic" (docs/realistic_renders.md gives the reasons):
// shadows on, 4x MSAA, exposure ±20 %, gamma ±0.1, PSF sigma 0.7 px, 3000 e- at full scale, 2 DN read noise.
// Throws std::invalid_argument naming the preset for any other name.
inline ImageRealism ImageRealismPreset(const std::string& name) {
  ImageRealism r;
  if (name == "clean") return r;
  if (name == "realistic") {
    r.enabled = true;
    r.shadows = true;
    r.msaa_samples = 4;
    r.gain_jitter = 0.2;
    r.gamma_jitter = 0.1;
    r.psf_sigma_px = 0.7;
    r.full_well_e = 3000.0;
    r.read_noise_dn = 2.0;
    return r;
  }
  throw std::invalid_argument("realism: expected clean or realistic, got '" + name + "'");
}

// Sets one field from text, for command lines: key = a field name above except `enabled` (shadows takes
// true/false). Throws std::invalid_argument naming the key for an unknown key or unreadable value; the
// range is ValidateImageRealism's job.
inline void SetImageRealismField(ImageRealism* r, const std::string& key, const std::string& value) {
  auto num = [&]() {
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != value.size())
      throw std::invalid_argument("realism." + key + ": expected a number, got '" + value + "'");
    return v;
  };
  if (key == "shadows") {
    if (value != "true" && value != "false")
      throw std::invalid_argument("realism.shadows: expected true or false, got '" + value + "'");
    r->shadows = value == "true";
  } else if (key == "msaa_samples") {
    const double v = num();
    if (v != std::floor(v))
      throw std::invalid_argument("realism.msaa_samples: expected an integer, got '" + value + "'");
    r->msaa_samples = static_cast<int>(std::max(-1.0, std::min(v, 1e6)));
  } else if (key == "gain_jitter") {
    r->gain_jitter = num();
  } else if (key == "gamma_jitter") {
    r->gamma_jitter = num();
  } else if (key == "psf_sigma_px") {
    r->psf_sigma_px = num();
  } else if (key == "full_well_e") {
    r->full_well_e = num();
  } else if (key == "read_noise_dn") {
    r->read_noise_dn = num();
  } else if (key == "seed") {
    const double v = num();
    if (v < 0 || v != std::floor(v) || v > 9e15)
      throw std::invalid_argument("realism.seed: expected an integer >= 0, got '" + value + "'");
    r->seed = static_cast<uint64_t>(v);
  } else {
    throw std::invalid_argument("realism: unknown key '" + key +
                                "'; known: shadows, msaa_samples, gain_jitter, gamma_jitter, psf_sigma_px, "
                                "full_well_e, read_noise_dn, seed");
  }
}

// Throws std::invalid_argument "realism.<field>: expected ..., got ..." for a value outside its range.
inline void ValidateImageRealism(const ImageRealism& r) {
  auto fail = [](const std::string& field, const std::string& expected, double got) {
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", got);
    throw std::invalid_argument("realism." + field + ": expected " + expected + ", got " + b);
  };
  if (r.msaa_samples < 0 || r.msaa_samples > 16) fail("msaa_samples", "an integer in [0, 16]", r.msaa_samples);
  if (!(r.gain_jitter >= 0.0 && r.gain_jitter < 1.0)) fail("gain_jitter", "a number in [0, 1)", r.gain_jitter);
  if (!(r.gamma_jitter >= 0.0 && r.gamma_jitter < 1.0)) fail("gamma_jitter", "a number in [0, 1)", r.gamma_jitter);
  if (!(r.psf_sigma_px >= 0.0 && r.psf_sigma_px <= 10.0))
    fail("psf_sigma_px", "a number of pixels in [0, 10]", r.psf_sigma_px);
  if (!(r.full_well_e == 0.0 || (r.full_well_e >= 10.0 && std::isfinite(r.full_well_e))))
    fail("full_well_e", "0 (no shot noise) or a finite number of electrons >= 10", r.full_well_e);
  if (!(r.read_noise_dn >= 0.0 && r.read_noise_dn <= 64.0))
    fail("read_noise_dn", "a number of DN in [0, 64]", r.read_noise_dn);
}

}  // namespace tb
