#include "evaluation/perception_json.h"

#include <cmath>

namespace tb {
namespace {

using json = nlohmann::json;

json Vec(const cv::Point2d& p) { return {p.x, p.y}; }
json Vec(const cv::Vec3d& c) { return {c[0], c[1], c[2]}; }
json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
json RowMajor(const cv::Mat& m) {
  json a = json::array();
  if (m.empty()) return a;
  cv::Mat d;
  m.convertTo(d, CV_64F);
  for (int r = 0; r < d.rows; ++r)
    for (int c = 0; c < d.cols; ++c) a.push_back(d.at<double>(r, c));
  return a;
}

}  // namespace

json ToJson(const Primitive2D& p) {
  return {{"pos", Vec(p.pos)},
          {"theta", p.theta},
          {"phase", p.phase},
          {"amplitude", p.amplitude},
          {"i1d_confidence", p.i1d_confidence},
          {"origin_variance", p.origin_variance},
          {"line_variance", p.line_variance},
          {"is_line", p.is_line},
          {"c_left", Vec(p.c_left)},
          {"c_middle", Vec(p.c_middle)},
          {"c_right", Vec(p.c_right)},
          {"flow", p.has_flow ? Vec(p.flow) : json(nullptr)},
          {"rho", p.rho}};
}

json ToJson(const StereoHypothesis& h, int index) {
  return {{"index", index},
          {"left", h.left},
          {"right", h.right},
          {"disparity", h.disparity},
          {"right_point", Vec(h.right_point)},
          {"row_offset", h.row_offset},
          {"d_orientation", h.d.orientation},
          {"d_phase", h.d.phase},
          {"d_colour", h.d.colour},
          {"d_flow", h.d.has_flow ? json(h.d.flow) : json(nullptr)},
          {"distance", h.distance},
          {"internal_confidence", h.internal_confidence},
          {"external_confidence", h.external_confidence},
          {"rejected", h.rejected}};
}

json ToJson(const Primitive3D& p, const Primitive3D& w) {
  return {{"X_C1", Vec(p.X)},
          {"t_C1", Vec(p.t)},
          {"gamma_C1", Vec(p.gamma)},
          {"X_W", Vec(w.X)},
          {"t_W", Vec(w.t)},
          {"gamma_W", Vec(w.gamma)},
          {"phase", p.phase},
          {"is_line", p.is_line},
          {"c_left", Vec(p.c_left)},
          {"c_middle", Vec(p.c_middle)},
          {"c_right", Vec(p.c_right)},
          {"left", p.left},
          {"right", p.right},
          {"hypothesis", p.hypothesis},
          {"left_pos", Vec(p.left_pos)},
          {"right_pos", Vec(p.right_pos)},
          {"confidence", p.confidence},
          {"external_confidence", p.external_confidence},
          {"conditioning", p.conditioning},
          {"relative_conditioning", p.relative_conditioning},
          {"depth_reliable", p.depth_reliable},
          {"orientation_source", p.orientation_source},
          {"group", p.group}};
}

json CalibrationSummary(const StereoCalibration& c) {
  json j = {{"image_width", c.image_size.width}, {"image_height", c.image_size.height}};
  if (c.rectified()) {
    cv::Mat P1, P2;
    c.P1.convertTo(P1, CV_64F);
    c.P2.convertTo(P2, CV_64F);
    j["fx"] = P1.at<double>(0, 0);
    j["fy"] = P1.at<double>(1, 1);
    j["cx"] = P1.at<double>(0, 2);
    j["cy"] = P1.at<double>(1, 2);
    // P2 = K [I | −B·e_x] for a horizontal rectified rig: B = −P2(0,3) / fx.
    j["baseline_m"] = -P2.at<double>(0, 3) / P2.at<double>(0, 0);
  }
  j["P1"] = RowMajor(c.P1);
  j["P2"] = RowMajor(c.P2);
  j["R1"] = RowMajor(c.R1);
  j["K1"] = RowMajor(c.K1);
  j["D1"] = RowMajor(c.D1);
  json X = json::array();
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k) X.push_back(c.X_WC1.matrix()(r, k));
  j["X_WC1"] = X;
  return j;
}

json ParamsSummary(const StereoFrontEndParams& p) {
  json j = {{"sigma", p.primitives.sigma},
            {"d_leb", p.primitives.d_leb},
            {"rho", p.primitives.rho},
            {"min_origin_variance", p.primitives.min_origin_variance},
            {"max_line_variance", p.primitives.max_line_variance},
            {"min_disparity", p.matching.min_disparity},
            {"max_disparity", p.matching.max_disparity},
            {"epipolar_tolerance", p.matching.epipolar_tolerance},
            {"weights",
             {{"orientation", p.matching.weights.orientation},
              {"phase", p.matching.weights.phase},
              {"colour", p.matching.weights.colour},
              {"flow", p.matching.weights.flow}}},
            {"use_external_confidence", p.use_external_confidence},
            {"external_threshold", p.external.threshold},
            {"external_iterations", p.external.iterations},
            {"smoothing_iterations", p.smoothing_iterations},
            {"best_only", p.reconstruction.best_only},
            {"min_conditioning", p.reconstruction.min_conditioning}};
  // Only when on, so that the default document is unchanged.
  if (p.hypotheses.max_hypotheses > 1) {
    j["hypotheses"] = {{"max_hypotheses", p.hypotheses.max_hypotheses},
                       {"margin", p.hypotheses.margin},
                       {"min_separation", p.hypotheses.min_separation},
                       {"include_unmatched", p.hypotheses.include_unmatched}};
  }
  return j;
}

json PerceptionToJson(const StereoPerception& s, const StereoCalibration& calibration,
                      const StereoFrontEndParams& params, const json& input, const json& extra_timing_ms,
                      const PerceptionJsonOptions& options) {
  json doc;
  doc["schema"] = kPerceptionSchema;
  doc["input"] = input;
  doc["calibration"] = CalibrationSummary(calibration);
  doc["params"] = ParamsSummary(params);
  json timing = {{"extract_left", s.timing.extract_left},
                 {"extract_right", s.timing.extract_right},
                 {"match", s.timing.match},
                 {"group", s.timing.group},
                 {"external", s.timing.external},
                 {"reconstruct", s.timing.reconstruct},
                 {"smooth", s.timing.smooth},
                 {"front_end_total", s.timing.total}};
  for (const auto& [k, v] : extra_timing_ms.items()) timing[k] = v;
  doc["timing_ms"] = timing;

  int matched = 0;
  for (int b : s.matches.best) matched += b >= 0 ? 1 : 0;
  doc["counts"] = {{"left", s.left.size()},
                   {"right", s.right.size()},
                   {"hypotheses", s.matches.hypotheses.size()},
                   {"matched_left", matched},
                   {"primitives3d", CountBestHypotheses(s.primitives)},
                   {"groups_left", s.left_groups.num_groups},
                   {"groups_right", s.right_groups.num_groups}};

  auto image = [](const std::vector<Primitive2D>& prims, const Grouping& g, const std::vector<int>* best) {
    json a = json::array();
    for (size_t i = 0; i < prims.size(); ++i) {
      json p = ToJson(prims[i]);
      p["index"] = i;
      p["group"] = i < g.group.size() ? g.group[i] : -1;
      if (best) p["best_hypothesis"] = (*best)[i];
      a.push_back(p);
    }
    return a;
  };
  doc["left"] = image(s.left, s.left_groups, &s.matches.best);
  doc["right"] = image(s.right, s.right_groups, nullptr);

  json chosen = json::array();
  for (size_t i = 0; i < s.matches.best.size(); ++i) {
    const int h = s.matches.best[i];
    if (h < 0) continue;
    json m = ToJson(s.matches.hypotheses[h], h);
    m["candidates"] = s.matches.CandidateCount(static_cast<int>(i));
    chosen.push_back(m);
  }
  doc["matches"] = chosen;
  if (options.all_hypotheses) {
    json all = json::array();
    for (size_t h = 0; h < s.matches.hypotheses.size(); ++h)
      all.push_back(ToJson(s.matches.hypotheses[h], static_cast<int>(h)));
    doc["hypotheses"] = all;
  }

  // Rank 0 in "primitives3d" (unchanged by the multiple-hypothesis option); the alternatives, if any,
  // in "alternatives3d" with their rank.
  json p3 = json::array(), alt = json::array();
  for (const Primitive3D& p : s.primitives) {
    json q = ToJson(p, ToWorld(p, calibration));
    if (IsBestHypothesis(p)) {
      p3.push_back(q);
    } else {
      q["hypothesis_rank"] = p.hypothesis_rank;
      alt.push_back(q);
    }
  }
  doc["primitives3d"] = p3;
  if (!alt.empty()) doc["alternatives3d"] = alt;
  return doc;
}

}  // namespace tb
