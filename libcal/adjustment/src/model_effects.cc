#include "model_effects.h"

namespace robocal::adjustment_internal {

StatusOr<ModelEffects> FindModelEffects(const std::vector<ParameterBlock>& blocks,
                                        bool hand_eye_only, bool chain_only,
                                        const std::string& what, const std::string& observations) {
  ModelEffects effects;
  for (size_t b = 0; b < blocks.size(); ++b) {
    const ParameterBlock& block = blocks[b];
    const EffectHooks hook = EffectHooks::Of(KindOf(block), block.Size());
    if (!hook.HasHook()) continue;
    if (hook.OnChain() && hand_eye_only) {
      return Status::Error(what + ": model extension " + block.label +
                           " acts on the joint readings or the kinematic parameters; the " +
                           observations + " give flange poses");
    }
    if (!hook.OnChain() && chain_only) {
      return Status::Error(what + ": model extension " + block.label +
                           " acts on the target points or the sensor's measurements; the " +
                           observations +
                           " take joint-space and kinematic-parameter effects only");
    }
    effects.blocks.push_back(static_cast<int>(b));
    effects.hooks.push_back(hook);
    effects.labels.push_back(block.label);
  }
  return effects;
}

}  // namespace robocal::adjustment_internal
