// The model extensions of a problem at their hooks (parameter_blocks.h), the
// same for every observation kind: which blocks the cost functions take
// after their own, with which hook (reprojection_cost.h, scan_plane_cost.h).
#pragma once

#include <string>
#include <vector>

#include "robocal/parameter_blocks.h"
#include "robocal/reprojection_cost.h"
#include "robocal/status.h"

namespace robocal::adjustment_internal {

struct ModelEffects {
  std::vector<int> blocks;          // indices into the blocks, in their (canonical) order
  std::vector<EffectHooks> hooks;   // of each
  std::vector<std::string> labels;  // of each (the extension's name, SystemState::extensions)
};

// The blocks with a hook. Errors, starting with `what` ("calibration"): a
// joint-space or kinematic-parameter hook when the `observations`
// ("captures", "scans") give flange poses (hand_eye_only); with chain_only
// (a condition that has only the pose chain's hooks), a target-space or
// sensor-space hook.
StatusOr<ModelEffects> FindModelEffects(const std::vector<ParameterBlock>& blocks,
                                        bool hand_eye_only, bool chain_only,
                                        const std::string& what, const std::string& observations);

}  // namespace robocal::adjustment_internal
