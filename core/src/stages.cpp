#include "granflow/stages.hpp"

namespace granflow {

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::setup:
      return "setup";
    case Stage::initial_integrate:
      return "initial_integrate";
    case Stage::pre_force:
      return "pre_force";
    case Stage::force:
      return "force";
    case Stage::post_force:
      return "post_force";
    case Stage::integrate:
      return "integrate";
    case Stage::gas_step:
      return "gas_step";
    case Stage::post_step:
      return "post_step";
    case Stage::output:
      return "output";
    case Stage::finish:
      return "finish";
    case Stage::fused_integrate:
      return "fused_integrate";
  }
  return "?";
}

std::string stage_mask_text(StageMask m) {
  std::string s;
  for (Stage st : kAllStages)
    if (m & bit(st)) s += (s.empty() ? "" : ", ") + std::string(stage_name(st));
  return s;
}

}  // namespace granflow
