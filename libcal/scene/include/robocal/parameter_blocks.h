// Parameter blocks: the unknowns x of the adjustment (paper eq. 21), grouped
// into blocks of one kind each, and the registry of block kinds
// (docs/adjustment.md "Parameter blocks").
//
// A block kind declares, for a given system state,
//   - its blocks: contiguous values inside the SystemState, one full name per
//     value (grammar of parameter_name.h), the SI unit and a physical range;
//   - which of its parameters are estimated by default;
//   - for model extensions, where it enters the functional model (a hook):
//       joint space   q   -> q + delta(q; p)                  (JointSpaceEffect)
//       target space  p_w -> p_w + delta(p_w; p)              (TargetSpaceEffect)
//       sensor space  l   -> pi(p_s, i) + delta(pi(p_s, i); p) (PixelSpaceEffect)
//       kinematic     Delta -> Delta + delta(q, t; p)         (KinematicParameterEffect)
//       parameters    on the offsets of eqs. 9-13
//     The null value p = 0 must mean "no effect", so that a block can be
//     linearised at p = 0 without being part of the model (score tests).
// The built-in kinds, in canonical order: joint (offsets Delta, eqs. 9-13),
// hand_eye (T_s_t), world_base (T_b_w per station), camera (interior
// orientation, names from the sensor plugin). Further kinds register
// themselves (ROBOCAL_REGISTER_PARAMETER_BLOCK_KIND) and are active in a
// state only when the state holds values for them (EnableExtensionBlock).
//
// Adding a block kind: derive from ExtensionBlockKind, give the layout and
// the hook, register it — one file, no edit elsewhere.
#pragma once

#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/status.h"
#include "robocal/system_state.h"

namespace robocal {

// One scalar of a block.
struct BlockParameterInfo {
  std::string component;  // "theta", "tx", "s" (the part after the block name)
  std::string unit;       // SI unit ("m", "rad", "1", "m^-2", ...)
  double lower = -std::numeric_limits<double>::infinity();  // physical range (SI)
  double upper = std::numeric_limits<double>::infinity();
};

// One block inside a SystemState.
struct ParameterBlock {
  std::string kind;                 // the kind's Name()
  std::string label;                // "hand_eye", "world_base[1]", "joint" (all offsets)
  double* values = nullptr;         // points into the state; valid while its layout is unchanged
  std::vector<std::string> names;   // full parameter names, one per value
  std::vector<std::string> units;
  std::vector<double> lower, upper;
  int station = -1;                 // station of a per-station block, else -1

  int Size() const { return static_cast<int>(names.size()); }
};

// What an effect may depend on besides its parameters.
struct EffectContext {
  const double* joints = nullptr;  // readings q of the capture (null in hand-eye-only mode)
  int num_joints = 0;
  int station = 0;
  int capture = 0;
  const RobotModel* robot = nullptr;  // nominal model (null in hand-eye-only mode)
  // Capture time t, s after the dataset's first capture (its time_s, or the
  // capture's index in dataset order when the dataset has no times;
  // CaptureObservations::time_s).
  double time_s = 0.0;
};

// Hook 1, joint space: q -> q + delta(q; p). d_delta_d_p is num_joints x
// size, row-major; it may be null.
class JointSpaceEffect {
 public:
  virtual ~JointSpaceEffect() = default;
  virtual void Evaluate(const double* p, const EffectContext& context, double* delta,
                        double* d_delta_d_p) const = 0;
};

// Hook 2, target space: p_w -> p_w + delta(p_w; p). d_delta_d_p (3 x size) may be null.
class TargetSpaceEffect {
 public:
  virtual ~TargetSpaceEffect() = default;
  virtual void Evaluate(const double* p, const Eigen::Vector3d& p_w, const EffectContext& context,
                        Eigen::Vector3d* delta,
                        Eigen::Matrix<double, 3, Eigen::Dynamic>* d_delta_d_p) const = 0;
};

// Hook 3, sensor space (pixels): l -> pixel + delta(pixel; p). Either
// Jacobian may be null; d_delta_d_p is 2 x size.
class PixelSpaceEffect {
 public:
  virtual ~PixelSpaceEffect() = default;
  virtual void Evaluate(const double* p, const Eigen::Vector2d& pixel,
                        const EffectContext& context, Eigen::Vector2d* delta,
                        Eigen::Matrix<double, 2, Eigen::Dynamic>* d_delta_d_p,
                        Eigen::Matrix2d* d_delta_d_pixel) const = 0;
};

// Hook 4, kinematic-parameter space: Delta -> Delta + delta(q, t; p) on the
// offsets of eqs. (9)-(13), kParametersPerJoint per joint in the order
// theta, d, a, alpha, beta (robot_model.h), e.g. a drift of the link
// lengths in capture time. delta has 5 n values; d_delta_d_p is 5 n x size,
// row-major; it may be null.
class KinematicParameterEffect {
 public:
  virtual ~KinematicParameterEffect() = default;
  virtual void Evaluate(const double* p, const EffectContext& context, double* delta,
                        double* d_delta_d_p) const = 0;
};

class ParameterBlockKind {
 public:
  virtual ~ParameterBlockKind() = default;
  // The kind part of its names ("joint", "hand_eye", ...).
  virtual std::string Name() const = 0;
  virtual std::string Description() const = 0;
  // How its names look, for messages: "hand_eye.<tx|ty|tz|alpha|beta|gamma>".
  virtual std::string NamePattern() const { return Name() + ".<component>"; }
  // Its blocks in `state` (none when inactive there), pointing into `state`.
  virtual std::vector<ParameterBlock> Blocks(SystemState* state) const = 0;
  // Which values of `block` are estimated by default (size block.Size()).
  virtual std::vector<bool> FreeByDefault(const SystemState& state,
                                          const ParameterBlock& block) const = 0;
  // Hooks; null for the built-in kinds, which the cost functions know.
  virtual const JointSpaceEffect* JointEffect() const { return nullptr; }
  virtual const TargetSpaceEffect* TargetEffect() const { return nullptr; }
  virtual const PixelSpaceEffect* PixelEffect() const { return nullptr; }
  virtual const KinematicParameterEffect* KinematicEffect() const { return nullptr; }
};

// A model-extension kind whose values live in SystemState::extensions[Name()],
// one block; active only when enabled in a state.
class ExtensionBlockKind : public ParameterBlockKind {
 public:
  // The parameters for this system (may depend on the robot, e.g. one per joint).
  virtual std::vector<BlockParameterInfo> Layout(const SystemState& state) const = 0;

  std::vector<ParameterBlock> Blocks(SystemState* state) const override;
  // Default: every parameter estimated once the extension is enabled.
  std::vector<bool> FreeByDefault(const SystemState& state,
                                  const ParameterBlock& block) const override;
};

class ParameterBlockRegistry {
 public:
  // The built-in kinds, then every registered one, in registration order.
  static ParameterBlockRegistry& Global();

  // Error when the name is taken or not a valid kind name.
  Status Register(std::unique_ptr<ParameterBlockKind> kind);
  const ParameterBlockKind* Find(const std::string& name) const;
  const std::vector<std::unique_ptr<ParameterBlockKind>>& Kinds() const { return kinds_; }

 private:
  ParameterBlockRegistry();
  std::vector<std::unique_ptr<ParameterBlockKind>> kinds_;
};

// Every active block of `state`, canonical order (kinds in registry order).
std::vector<ParameterBlock> ParameterBlocksOf(SystemState* state);

// The physical range [lower, upper] of every parameter of every active block
// of `state`, by parameter name.
std::map<std::string, std::pair<double, double>> ParameterRangesOf(SystemState* state);

// The kind that owns a block.
const ParameterBlockKind& KindOf(const ParameterBlock& block);

// Activates extension `kind` in `state` at its null value p = 0 (keeps values
// already there when the layout size matches). Error names unknown kinds.
Status EnableExtensionBlock(const std::string& kind, SystemState* state);

// Names estimated by default: every active block's FreeByDefault, canonical
// order; without the joint offsets when `with_offsets` is false
// (hand-eye-only mode).
std::vector<std::string> DefaultFreeParameterNames(const SystemState& state, bool with_offsets);

// The one merge of fix / free lists into an estimated set (the dataset's
// calibration.fix/free and the command line's --fix/--free both use it):
// every name must exist in `state` (the error names it, `where` and what
// names the system has), a name in both lists is an error, `free` adds, `fix`
// removes; the result is in canonical order. Apply twice to let a later
// source (the command line) override an earlier one (the dataset).
StatusOr<std::vector<std::string>> ApplyFixFree(const SystemState& state,
                                                const std::vector<std::string>& estimated,
                                                const std::vector<std::string>& fix,
                                                const std::vector<std::string>& free,
                                                const std::string& where);

// The names every kind accepts, for error messages:
// "joint<i>.theta|d|a|alpha|beta, hand_eye.<tx..gamma>, ...".
std::string DescribeParameterNames();

namespace internal {
// The four built-in kinds (builtin_parameter_blocks.cc), canonical order.
std::vector<std::unique_ptr<ParameterBlockKind>> BuiltinParameterBlockKinds();

struct BlockKindRegistrar {
  explicit BlockKindRegistrar(std::unique_ptr<ParameterBlockKind> kind);
};
}  // namespace internal

// Registers `Type` (default-constructible) at static initialisation. Use in a
// .cc that is linked into the executable (not only into a static library).
#define ROBOCAL_REGISTER_PARAMETER_BLOCK_KIND(Type)                                   \
  static const ::robocal::internal::BlockKindRegistrar robocal_block_kind_##Type{    \
      std::make_unique<Type>()}

}  // namespace robocal
