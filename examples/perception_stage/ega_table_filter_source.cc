// The "ega_table_filter" grasp source (docs/developing.md): the "ega" reflex with the example
// perception stage (table_filter.h) plugged in between the stereo front end and grouping, through
// EgaGraspSource::set_input_hook. Its trials carry the plan-info variant "table_filter", so Table I
// gives them their own row ("plate [table_filter]") beside the plain reflex's ("plate").
// generator.params: every "ega" parameter (campaign/ega_source.h), plus table_min_height and
// table_max_height [m] (TableFilterParams; the table is the ega parameter floor_z, default 0).
#include <cstdlib>
#include <memory>

#include <nlohmann/json.hpp>

#include "campaign/ega_source.h"
#include "examples/perception_stage/table_filter.h"

namespace tb::examples {
namespace {

// The scenario without this stage's own keys (the ega source refuses unknown ones); *filter gets them.
Scenario SplitParams(Scenario s, TableFilterParams* filter) {
  std::map<std::string, std::string>& params = s.generator->params;
  for (const auto& [key, field] :
       {std::pair{"table_min_height", &filter->min_height}, std::pair{"table_max_height", &filter->max_height},
        std::pair{"floor_z", &filter->table_z}}) {
    auto it = params.find(key);
    if (it == params.end()) continue;
    char* end = nullptr;
    *field = std::strtod(it->second.c_str(), &end);
    if (it->second.empty() || *end != '\0')
      throw std::runtime_error(s.source_path + ": generator.params." + key + ": expected a number [m], got '" +
                               it->second + "'");
    if (std::string(key) != "floor_z") params.erase(it);  // floor_z is the ega source's too
  }
  try {
    filter->ValidateOrThrow();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(s.source_path + ": generator.params: " + e.what());
  }
  return s;
}

class EgaTableFilterSource : public RobotGraspSource {
 public:
  explicit EgaTableFilterSource(const Scenario& s) : inner_(SplitParams(s, &filter_)) {
    inner_.set_input_hook(
        [this](const StereoPerception&, const StereoCalibration&, ReflexInput* input) {
          before_ = static_cast<int>(input->primitives.size());
          dropped_ = FilterByTableHeight(filter_, input);
        },
        "table_filter");
  }
  std::string name() const override { return "ega_table_filter"; }
  int slots() const override { return inner_.slots(); }
  bool needs_camera() const override { return true; }
  void SetLayout(int layout_index, uint64_t layout_seed) override { inner_.SetLayout(layout_index, layout_seed); }
  std::vector<PlannedGrasp> Plan(Robot& robot) override {
    std::vector<PlannedGrasp> out = inner_.Plan(robot);
    nlohmann::json j = nlohmann::json::parse(inner_.LayoutInfo());
    j["table_filter"] = {{"before", before_}, {"dropped", dropped_}};
    info_ = j.dump();
    return out;
  }
  std::string LayoutInfo() const override { return info_; }
  bool WantsExplanation(int slot) const override { return inner_.WantsExplanation(slot); }
  void Explain(int slot, const TrialRecord& r, const cv::Mat& end_left, const std::string& path) override {
    inner_.Explain(slot, r, end_left, path);
  }

 private:
  TableFilterParams filter_;  // declared before inner_: SplitParams fills it first
  EgaGraspSource inner_;
  int before_ = 0, dropped_ = 0;
  std::string info_;
};

[[maybe_unused]] const bool kRegistered = [] {
  RegisterGraspSource("ega_table_filter", [](const Scenario& s) { return std::make_unique<EgaTableFilterSource>(s); });
  return true;
}();

}  // namespace
}  // namespace tb::examples
