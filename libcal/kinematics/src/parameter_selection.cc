#include "robocal/parameter_selection.h"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <random>
#include <set>

#include <ceres/jet.h>
#include <Eigen/Core>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "robocal/joint_coupling.h"
#include "robocal/kinematics.h"
#include "robocal/parameter_name.h"

namespace robocal {
namespace {

// The kind of the joint parameter names ("joint2.theta", parameter_name.h).
constexpr char kJointKind[] = "joint";

constexpr int kPoseColumns = 12;  // world-base (6) then hand-eye (6)
constexpr int kJetSize = kPoseColumns + kParametersPerJoint * kMaxJoints;
using Jet = ceres::Jet<double, kJetSize>;

// A column whose part orthogonal to the kept ones is below this (columns are
// normalised to length 1) adds nothing identifiable.
constexpr double kIndependenceTolerance = 1e-7;
// Configurations of the selection's Jacobian (seeded, deterministic).
constexpr int kSelectionConfigurations = 12;

std::vector<std::vector<double>> RandomConfigurations(const RobotModel& robot, int count) {
  std::mt19937 rng(20240613u);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), slide(-1.0, 1.0);
  std::vector<std::vector<double>> configurations(static_cast<size_t>(count));
  for (std::vector<double>& q : configurations) {
    if (!robot.Coupled()) {
      for (const NominalJoint& joint : robot.joints) {
        q.push_back(joint.type == JointType::kRevolute ? angle(rng) : slide(rng));
      }
      continue;
    }
    // Coupled joints: random readings r, the angles q = C r + q0.
    std::vector<double> readings;
    for (int joint : robot.coupling.reading_joints) {
      readings.push_back(robot.joints[static_cast<size_t>(joint)].type == JointType::kRevolute ? angle(rng)
                                                                                              : slide(rng));
    }
    q = JointAnglesFromReadings(robot, readings);
  }
  return configurations;
}

Eigen::MatrixXd NormalisedPoseJacobian(const RobotModel& robot, int num_configurations) {
  Eigen::MatrixXd jacobian =
      PoseOffsetJacobian(robot, RandomConfigurations(robot, num_configurations));
  for (Eigen::Index c = 0; c < jacobian.cols(); ++c) {
    const double norm = jacobian.col(c).norm();
    if (norm > 0.0) jacobian.col(c) /= norm;
  }
  return jacobian;
}

// The model the identifiability is decided on: every nominal angle within
// kParallelAxesTolerance of a multiple of 90 deg snapped to it, so that a
// nominal model carrying small true deviations (datasets written with
// --fixed-at truth) gives the decision of its design.
RobotModel DesignModel(const RobotModel& robot) {
  RobotModel design = robot;
  const auto snap = [](double angle) {
    const double quarter = std::round(angle / (M_PI / 2));
    return std::abs(angle - quarter * M_PI / 2) < kParallelAxesTolerance ? quarter * M_PI / 2 : angle;
  };
  for (NominalJoint& joint : design.joints) {
    joint.theta = snap(joint.theta);
    joint.alpha = snap(joint.alpha);
    joint.beta = snap(joint.beta);
  }
  return design;
}

// Columns `columns` of `jacobian` with the part in the span of `span` removed.
Eigen::MatrixXd Remainder(const Eigen::MatrixXd& jacobian, const std::vector<int>& span,
                          const std::vector<int>& columns) {
  Eigen::MatrixXd basis(jacobian.rows(), static_cast<Eigen::Index>(span.size()));
  for (size_t c = 0; c < span.size(); ++c) basis.col(static_cast<Eigen::Index>(c)) = jacobian.col(span[c]);
  Eigen::MatrixXd out(jacobian.rows(), static_cast<Eigen::Index>(columns.size()));
  for (size_t c = 0; c < columns.size(); ++c) out.col(static_cast<Eigen::Index>(c)) = jacobian.col(columns[c]);
  if (span.empty()) return out;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(basis);
  const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(jacobian.rows(), qr.rank());
  for (int pass = 0; pass < 2; ++pass) out -= q * (q.transpose() * out);
  return out;
}

int RankOf(const Eigen::MatrixXd& columns) {
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(columns.rows(), columns.cols());
  qr.setThreshold(kIndependenceTolerance);
  qr.compute(columns);
  return static_cast<int>(qr.rank());
}

// The pose parameters in the null space of the pose columns (components above 0.1 of the
// right singular vectors of the singular values below the tolerance).
std::vector<std::string> PoseNullSpace(const Eigen::MatrixXd& pose_columns) {
  static const char* const kNames[kPoseColumns] = {
      "base-side tx", "base-side ty", "base-side tz", "base-side alpha", "base-side beta", "base-side gamma",
      "tool-side tx", "tool-side ty", "tool-side tz", "tool-side alpha", "tool-side beta", "tool-side gamma"};
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(pose_columns, Eigen::ComputeFullV);
  std::vector<std::string> names;
  for (Eigen::Index k = 0; k < svd.singularValues().size(); ++k) {
    if (svd.singularValues()(k) > kIndependenceTolerance * svd.singularValues()(0)) continue;
    for (int c = 0; c < kPoseColumns; ++c) {
      if (std::abs(svd.matrixV()(c, k)) > 0.1) names.push_back(kNames[c]);
    }
  }
  return names;
}

// QR with column pivoting (modified Gram-Schmidt) of the remainders of
// `candidates` orthogonal to `kept`: at each step the candidate with the
// largest remainder becomes the next pivot and the others are orthogonalised
// against it; pivots above kIndependenceTolerance are appended to `kept`, the
// rest go to `dropped` with their remainder |R_kk|. Remainders within a factor
// kPivotTie of the largest count as equal and the first in chain order wins,
// so that the choice among exactly equivalent offsets (a SCARA's a2 and a3)
// does not follow rounding.
void PivotedSelection(const Eigen::MatrixXd& jacobian, const std::vector<int>& candidates,
                      std::vector<int>* kept, std::vector<std::pair<int, double>>* dropped) {
  constexpr double kPivotTie = 1.0 - 1e-6;
  Eigen::MatrixXd rest = Remainder(jacobian, *kept, candidates);
  std::vector<bool> done(candidates.size(), false);
  for (size_t step = 0; step < candidates.size(); ++step) {
    double largest = -1.0;
    for (size_t c = 0; c < candidates.size(); ++c) {
      if (!done[c]) largest = std::max(largest, rest.col(static_cast<Eigen::Index>(c)).norm());
    }
    if (largest < kIndependenceTolerance) {
      // Nothing independent is left: the remaining candidates are dropped.
      for (size_t c = 0; c < candidates.size(); ++c) {
        if (!done[c]) dropped->push_back({candidates[c], rest.col(static_cast<Eigen::Index>(c)).norm()});
      }
      return;
    }
    size_t pivot = 0;
    while (done[pivot] || rest.col(static_cast<Eigen::Index>(pivot)).norm() < kPivotTie * largest) ++pivot;
    done[pivot] = true;
    kept->push_back(candidates[pivot]);
    const Eigen::VectorXd q = rest.col(static_cast<Eigen::Index>(pivot)) / largest;
    for (size_t c = 0; c < candidates.size(); ++c) {
      if (done[c]) continue;
      const Eigen::Index k = static_cast<Eigen::Index>(c);
      for (int pass = 0; pass < 2; ++pass) rest.col(k) -= q.dot(rest.col(k)) * q;
    }
  }
}

// Rule 1 and 2 of the header: may offset `parameter` of joint `joint` (0-based) be estimated?
bool StructuralCandidate(const RobotModel& robot, int joint, int parameter) {
  const NominalJoint& nominal = robot.joints[static_cast<size_t>(joint)];
  if (joint == robot.NumJoints() - 1) return false;  // last joint: hand-eye absorbs it
  if (joint == 0 && (parameter == kJointTheta || parameter == kJointD)) return false;
  const bool parallel = NominallyParallelAxes(nominal);
  if (parameter == kJointD) return !parallel;
  if (parameter == kJointBeta) return parallel;
  return true;
}

}  // namespace

Eigen::MatrixXd PoseOffsetJacobian(const RobotModel& robot,
                                   const std::vector<std::vector<double>>& configurations) {
  const int n = robot.NumJoints();
  ROBOCAL_CHECK(n >= 1 && n <= kMaxJoints, "robot with " << n << " joints");
  const int columns = kPoseColumns + kParametersPerJoint * n;
  Eigen::MatrixXd jacobian(6 * static_cast<Eigen::Index>(configurations.size()), columns);
  std::vector<Jet> parameters(static_cast<size_t>(columns));
  for (int c = 0; c < columns; ++c) parameters[static_cast<size_t>(c)] = Jet(0.0, c);
  const std::vector<double> zero(static_cast<size_t>(kParametersPerJoint * n), 0.0);
  for (size_t k = 0; k < configurations.size(); ++k) {
    const std::vector<double>& q = configurations[k];
    ROBOCAL_CHECK(static_cast<int>(q.size()) == n, "configuration " << k << " has " << q.size()
                                                                    << " readings for " << n
                                                                    << " joints");
    const Rigid3<Jet> T = RigidFromPose(parameters.data()) *
                          ForwardKinematics<Jet>(robot, q.data(), parameters.data() + kPoseColumns) *
                          RigidFromPose(parameters.data() + 6);
    const Rigid3<Jet> error =
        ForwardKinematics<double>(robot, q.data(), zero.data()).Inverse().Cast<Jet>() * T;
    const Eigen::Matrix<Jet, 3, 3>& r = error.rotation;
    const Jet rows[6] = {error.translation(0), error.translation(1), error.translation(2),
                         (r(2, 1) - r(1, 2)) * 0.5, (r(0, 2) - r(2, 0)) * 0.5,
                         (r(1, 0) - r(0, 1)) * 0.5};
    for (int row = 0; row < 6; ++row) {
      jacobian.row(static_cast<Eigen::Index>(6 * k) + row) = rows[row].v.head(columns).transpose();
    }
  }
  return jacobian;
}

int MinimalParameterCount(const RobotModel& robot) {
  return 4 * robot.NumRevolute() + 2 * robot.NumPrismatic() + 6;
}

bool NominallyParallelAxes(const NominalJoint& joint) {
  return std::abs(std::sin(joint.alpha)) < kParallelAxesTolerance;
}

ParameterSelection SelectEstimatedOffsets(const RobotModel& robot) {
  const int n = robot.NumJoints();
  ParameterSelection selection;
  selection.estimated.assign(static_cast<size_t>(kParametersPerJoint * n), false);
  const Eigen::MatrixXd jacobian = NormalisedPoseJacobian(DesignModel(robot), kSelectionConfigurations);
  selection.pose_rank = RankOf(jacobian.leftCols(kPoseColumns));
  selection.minimal_count = RankOf(jacobian) - selection.pose_rank;
  if (selection.pose_rank < kPoseColumns) selection.pose_null_space = PoseNullSpace(jacobian.leftCols(kPoseColumns));
  std::vector<int> candidates, others;
  for (int index = 0; index < kParametersPerJoint * n; ++index) {
    const bool candidate = StructuralCandidate(robot, index / kParametersPerJoint, index % kParametersPerJoint);
    (candidate ? candidates : others).push_back(kPoseColumns + index);
  }
  selection.rule_candidates = static_cast<int>(candidates.size());
  std::vector<int> kept;
  for (int c = 0; c < kPoseColumns; ++c) kept.push_back(c);
  std::vector<std::pair<int, double>> dropped;
  PivotedSelection(jacobian, candidates, &kept, &dropped);
  const int from_rules = static_cast<int>(kept.size()) - kPoseColumns;
  selection.by_rules = dropped.empty() && from_rules == selection.minimal_count &&
                       selection.pose_rank == kPoseColumns;
  if (from_rules < selection.minimal_count) {
    // The rules left out identifiable offsets: the QR takes them from the rest.
    std::vector<std::pair<int, double>> unused;
    PivotedSelection(jacobian, others, &kept, &unused);
    for (size_t k = static_cast<size_t>(kPoseColumns + from_rules); k < kept.size(); ++k) {
      selection.added.push_back(kept[k] - kPoseColumns);
    }
  }
  for (size_t k = kPoseColumns; k < kept.size(); ++k) {
    selection.estimated[static_cast<size_t>(kept[k] - kPoseColumns)] = true;
  }
  for (const auto& [column, remainder] : dropped) {
    selection.dropped.push_back({column - kPoseColumns, remainder});
  }
  return selection;
}

std::vector<bool> DefaultEstimatedOffsets(const RobotModel& robot) {
  return SelectEstimatedOffsets(robot).estimated;
}

std::string ParameterSelectionReport(const RobotModel& robot, const ParameterSelection& selection) {
  std::ostringstream text;
  text << "robot " << robot.name << ": " << CountEstimated(selection.estimated) << " of "
       << selection.estimated.size() << " offsets estimated (" << selection.minimal_count
       << " identifiable beside the poses; 4r + 2p + 6 - 12 = " << MinimalParameterCount(robot) - kPoseColumns
       << "); ";
  if (selection.pose_rank < kPoseColumns) {
    text << "the world-base and hand-eye poses have rank " << selection.pose_rank
         << " of 12 with this robot (undetermined together:";
    for (const std::string& name : selection.pose_null_space) text << " " << name;
    text << "; fix one, e.g. hand_eye.tz for parallel axes); ";
  }
  if (selection.by_rules) {
    text << "the rules of Section 3.3 (beta for parallel axes, d otherwise; theta1, d1 and the last joint "
            "fixed) give a minimal set";
  } else {
    text << "the rules of Section 3.3 give " << selection.rule_candidates
         << " candidates, not a minimal set; chosen by QR with column pivoting of the nominal pose "
            "Jacobian over "
         << kSelectionConfigurations << " random configurations";
    if (!selection.dropped.empty()) {
      text << "; dropped (remainder):";
      for (const auto& [index, remainder] : selection.dropped) {
        text << " " << OffsetName(index) << " (" << std::setprecision(2) << remainder << ")";
      }
    }
    if (!selection.added.empty()) {
      text << "; added:";
      for (int index : selection.added) text << " " << OffsetName(index);
    }
  }
  text << "; estimated:";
  for (size_t i = 0; i < selection.estimated.size(); ++i) {
    if (selection.estimated[i]) text << " " << OffsetName(static_cast<int>(i));
  }
  return text.str();
}

int CountEstimated(const std::vector<bool>& estimated) {
  int count = 0;
  for (bool e : estimated) count += e ? 1 : 0;
  return count;
}

std::string OffsetName(int index) {
  ROBOCAL_CHECK(index >= 0, "negative offset index " << index);
  return FormatSuffixIndexedName(kJointKind, index / kParametersPerJoint + 1,
                                 JointParameterName(index % kParametersPerJoint));
}

bool IsJointParameterName(const std::string& name) {
  const ParameterName prefix = ParameterNamePrefix(name);
  return prefix.kind == kJointKind && prefix.index_style == ParameterName::IndexStyle::kSuffix;
}

StatusOr<int> OffsetIndexFromName(const RobotModel& robot, const std::string& name) {
  const std::string expected = "expected joint<i>.theta|d|a|alpha|beta with i in 1.." +
                               std::to_string(robot.NumJoints()) + " (robot " + robot.name + ")";
  ParameterName parsed;
  if (!ParseParameterName(name, &parsed) || parsed.kind != kJointKind ||
      parsed.index_style != ParameterName::IndexStyle::kSuffix) {
    return Status::Error("parameter \"" + name + "\": " + expected);
  }
  const int joint = parsed.index;
  if (joint < 1 || joint > robot.NumJoints()) {
    return Status::Error("parameter \"" + name + "\": no joint " + std::to_string(joint) + "; " +
                         expected);
  }
  for (int p = 0; p < kParametersPerJoint; ++p) {
    if (parsed.component == JointParameterName(p)) return kParametersPerJoint * (joint - 1) + p;
  }
  return Status::Error("parameter \"" + name + "\": unknown joint parameter \"" +
                       parsed.component + "\"; " + expected);
}

int PoseJacobianRank(const RobotModel& robot, const std::vector<bool>& estimated,
                     int num_configurations) {
  ROBOCAL_CHECK(static_cast<int>(estimated.size()) == kParametersPerJoint * robot.NumJoints(),
                "mask of " << estimated.size() << " entries");
  const Eigen::MatrixXd full = NormalisedPoseJacobian(robot, num_configurations);
  std::vector<int> columns;
  for (int c = 0; c < kPoseColumns; ++c) columns.push_back(c);
  for (size_t i = 0; i < estimated.size(); ++i) {
    if (estimated[i]) columns.push_back(kPoseColumns + static_cast<int>(i));
  }
  Eigen::MatrixXd selected(full.rows(), static_cast<Eigen::Index>(columns.size()));
  for (size_t c = 0; c < columns.size(); ++c) selected.col(static_cast<Eigen::Index>(c)) = full.col(columns[c]);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(selected);
  const Eigen::VectorXd& singular = svd.singularValues();
  int rank = 0;
  for (Eigen::Index i = 0; i < singular.size(); ++i) {
    if (singular(i) > 1e-7 * singular(0)) ++rank;
  }
  return rank;
}

}  // namespace robocal
