// JSON forms of the device layer's data, shared by the recording and the replay drivers
// (docs/record_replay.md gives the file format). Every double goes through nlohmann::json, which
// writes the shortest text that reads back to the same double, so a value survives a round trip
// bit for bit. Non-finite values are written as null and read back as NaN (a recorded NaN reading
// replays as a NaN, which the device layer then faults on, as it did live).
// Readers throw std::runtime_error naming the missing or mistyped field.
#pragma once

#include <nlohmann/json.hpp>

#include "devices/end_effector.h"
#include "devices/fingertip_sensor.h"
#include "devices/gripper.h"
#include "devices/safety_limits.h"
#include "devices/status.h"

namespace tb::stream {

using Json = nlohmann::json;

Json Num(double v);                                // null for NaN/inf
double NumFrom(const Json& j, const char* field);  // null -> NaN

Json PoseJson(const Pose& X);  // [R00 R01 R02 R10 .. R22 tx ty tz]: 12 numbers, exact
Pose PoseFrom(const Json& j, const char* field);
Json Vec3Json(const Vec3& v);
Vec3 Vec3From(const Json& j, const char* field);

Json StatusJson(const Status& s);  // {"code": "ok"} or {"code": "fault", "message": "..."}
Status StatusFrom(const Json& j);
StatusCode StatusCodeFrom(const std::string& name);  // throws for an unknown name

Json EndEffectorStateJson(const EndEffectorState& s);
EndEffectorState EndEffectorStateFrom(const Json& j);
Json GripperStateJson(const GripperState& s);
GripperState GripperStateFrom(const Json& j);
Json GripperCommandJson(const GripperCommand& c);
GripperCommand GripperCommandFrom(const Json& j);
Json TactileFrameJson(const TactileFrame& f);
TactileFrame TactileFrameFrom(const Json& j);

Json SafetyLimitsJson(const SafetyLimits& l);
SafetyLimits SafetyLimitsFrom(const Json& j);
Json GripperInfoJson(const GripperInfo& i);
GripperInfo GripperInfoFrom(const Json& j);
Json TipInfoJson(const TipInfo& t);
TipInfo TipInfoFrom(const Json& j);

// The JSON document in file p, or std::runtime_error "<p>: cannot open" / "<p>: not valid JSON: ...".
Json ReadJsonFile(const std::string& p);

// j[field], or std::runtime_error "missing field '<field>'".
const Json& At(const Json& j, const char* field);

}  // namespace tb::stream
