#include "devices/drivers/stream_json.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

namespace tb::stream {

Json ReadJsonFile(const std::string& p) {
  std::ifstream f(p);
  if (!f) throw std::runtime_error(p + ": cannot open");
  try {
    return Json::parse(f);
  } catch (const std::exception& e) {
    throw std::runtime_error(p + ": not valid JSON: " + e.what());
  }
}

const Json& At(const Json& j, const char* field) {
  if (!j.is_object() || !j.contains(field)) throw std::runtime_error(std::string("missing field '") + field + "'");
  return j.at(field);
}

Json Num(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

double NumFrom(const Json& j, const char* field) {
  if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!j.is_number()) throw std::runtime_error(std::string("field '") + field + "': expected a number or null");
  return j.get<double>();
}

namespace {
std::vector<double> Numbers(const Json& j, const char* field, size_t n) {
  if (!j.is_array() || j.size() != n) {
    throw std::runtime_error(std::string("field '") + field + "': expected an array of " + std::to_string(n) +
                             " numbers");
  }
  std::vector<double> out(n);
  for (size_t k = 0; k < n; ++k) out[k] = NumFrom(j[k], field);
  return out;
}
}  // namespace

Json PoseJson(const Pose& X) {
  Json a = Json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a.push_back(Num(X.linear()(r, c)));
  for (int r = 0; r < 3; ++r) a.push_back(Num(X.translation()(r)));
  return a;
}

Pose PoseFrom(const Json& j, const char* field) {
  const std::vector<double> v = Numbers(j, field, 12);
  Pose X = Pose::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = v[3 * static_cast<size_t>(r) + static_cast<size_t>(c)];
  for (int r = 0; r < 3; ++r) X.translation()(r) = v[9 + static_cast<size_t>(r)];
  return X;
}

Json Vec3Json(const Vec3& v) { return Json::array({Num(v.x()), Num(v.y()), Num(v.z())}); }
Vec3 Vec3From(const Json& j, const char* field) {
  const std::vector<double> v = Numbers(j, field, 3);
  return {v[0], v[1], v[2]};
}

StatusCode StatusCodeFrom(const std::string& name) {
  for (StatusCode c :
       {StatusCode::kOk, StatusCode::kNotActive, StatusCode::kInvalidArgument, StatusCode::kLimitExceeded,
        StatusCode::kFault, StatusCode::kTimeout, StatusCode::kUnavailable}) {
    if (name == ToString(c)) return c;
  }
  throw std::runtime_error("field 'status.code': unknown status code '" + name + "'");
}

Json StatusJson(const Status& s) {
  Json j = {{"code", ToString(s.code())}};
  if (!s.ok()) j["message"] = s.message();
  return j;
}

Status StatusFrom(const Json& j) {
  const StatusCode c = StatusCodeFrom(At(j, "code").get<std::string>());
  if (c == StatusCode::kOk) return Status::Ok();
  return {c, j.value("message", std::string())};
}

Json EndEffectorStateJson(const EndEffectorState& s) {
  return {{"stamp", Num(s.stamp)},
          {"X_WE", PoseJson(s.X_WE)},
          {"setpoint", PoseJson(s.setpoint)},
          {"force", Vec3Json(s.wrench.force)},
          {"torque", Vec3Json(s.wrench.torque)}};
}

EndEffectorState EndEffectorStateFrom(const Json& j) {
  EndEffectorState s;
  s.stamp = NumFrom(At(j, "stamp"), "stamp");
  s.X_WE = PoseFrom(At(j, "X_WE"), "X_WE");
  s.setpoint = PoseFrom(At(j, "setpoint"), "setpoint");
  s.wrench.force = Vec3From(At(j, "force"), "force");
  s.wrench.torque = Vec3From(At(j, "torque"), "torque");
  return s;
}

Json GripperStateJson(const GripperState& s) {
  return {{"stamp", Num(s.stamp)},
          {"width", Num(s.width)},
          {"width_rate", Num(s.width_rate)},
          {"target_width", Num(s.target_width)},
          {"moving", s.moving},
          {"stalled", s.stalled}};
}

GripperState GripperStateFrom(const Json& j) {
  GripperState s;
  s.stamp = NumFrom(At(j, "stamp"), "stamp");
  s.width = NumFrom(At(j, "width"), "width");
  s.width_rate = NumFrom(At(j, "width_rate"), "width_rate");
  s.target_width = NumFrom(At(j, "target_width"), "target_width");
  s.moving = At(j, "moving").get<bool>();
  s.stalled = At(j, "stalled").get<bool>();
  return s;
}

Json GripperCommandJson(const GripperCommand& c) {
  return {{"width", Num(c.width)}, {"speed", Num(c.speed)}, {"force", Num(c.force)}};
}

GripperCommand GripperCommandFrom(const Json& j) {
  GripperCommand c;
  c.width = NumFrom(At(j, "width"), "width");
  c.speed = NumFrom(At(j, "speed"), "speed");
  c.force = NumFrom(At(j, "force"), "force");
  return c;
}

Json TactileFrameJson(const TactileFrame& f) {
  Json tips = Json::array();
  for (const QuadrantReading& r : f.tips) {
    tips.push_back({{"q", Json::array({Num(r.q[0]), Num(r.q[1]), Num(r.q[2]), Num(r.q[3])})}, {"valid", r.valid}});
  }
  Json outer = Json::array();
  for (double o : f.outer) outer.push_back(Num(o));
  return {{"stamp", Num(f.stamp)}, {"tips", tips}, {"outer", outer}};
}

TactileFrame TactileFrameFrom(const Json& j) {
  TactileFrame f;
  f.stamp = NumFrom(At(j, "stamp"), "stamp");
  for (const Json& t : At(j, "tips")) {
    QuadrantReading r;
    const std::vector<double> q = Numbers(At(t, "q"), "tips[].q", 4);
    for (size_t k = 0; k < 4; ++k) r.q[k] = q[k];
    r.valid = At(t, "valid").get<bool>();
    f.tips.push_back(r);
  }
  for (const Json& o : At(j, "outer")) f.outer.push_back(NumFrom(o, "outer[]"));
  return f;
}

Json SafetyLimitsJson(const SafetyLimits& l) {
  return {{"max_linear_speed", l.max_linear_speed},      {"max_angular_speed", l.max_angular_speed},
          {"max_wrist_force", l.max_wrist_force},        {"max_grip_force", l.max_grip_force},
          {"max_finger_speed", l.max_finger_speed},      {"workspace_min", Vec3Json(l.workspace.min())},
          {"workspace_max", Vec3Json(l.workspace.max())}};
}

SafetyLimits SafetyLimitsFrom(const Json& j) {
  SafetyLimits l;
  l.max_linear_speed = NumFrom(At(j, "max_linear_speed"), "max_linear_speed");
  l.max_angular_speed = NumFrom(At(j, "max_angular_speed"), "max_angular_speed");
  l.max_wrist_force = NumFrom(At(j, "max_wrist_force"), "max_wrist_force");
  l.max_grip_force = NumFrom(At(j, "max_grip_force"), "max_grip_force");
  l.max_finger_speed = NumFrom(At(j, "max_finger_speed"), "max_finger_speed");
  l.workspace = Eigen::AlignedBox3d(Vec3From(At(j, "workspace_min"), "workspace_min"),
                                    Vec3From(At(j, "workspace_max"), "workspace_max"));
  l.ValidateOrThrow();
  return l;
}

Json GripperInfoJson(const GripperInfo& i) {
  return {
      {"min_width", i.min_width}, {"max_width", i.max_width}, {"max_force", i.max_force}, {"max_speed", i.max_speed}};
}

GripperInfo GripperInfoFrom(const Json& j) {
  GripperInfo i;
  i.min_width = NumFrom(At(j, "min_width"), "min_width");
  i.max_width = NumFrom(At(j, "max_width"), "max_width");
  i.max_force = NumFrom(At(j, "max_force"), "max_force");
  i.max_speed = NumFrom(At(j, "max_speed"), "max_speed");
  return i;
}

Json TipInfoJson(const TipInfo& t) { return {{"name", t.name}, {"unit", t.unit}, {"sample_rate", t.sample_rate}}; }

TipInfo TipInfoFrom(const Json& j) {
  TipInfo t;
  t.name = At(j, "name").get<std::string>();
  t.unit = At(j, "unit").get<std::string>();
  t.sample_rate = NumFrom(At(j, "sample_rate"), "sample_rate");
  return t;
}

}  // namespace tb::stream
