// Inverse kinematics on the DHHM model (paper Section 3.2, last paragraphs;
// docs/kinematics.md "Inverse kinematics").
//
// SolveInverseKinematics finds joint readings q with T_b_t(q, offsets) equal
// to the target (6-DoF pose, eq. 6):
//  - UR-like nominal model (6 revolute joints, alpha~ = (90, 0, 0, 90, -90, 0)
//    deg, a~1 = a~4 = a~5 = a~6 = 0, d~2 = d~3 = 0, beta~ = 0): all analytic
//    solutions on the nominal model are computed and each is refined on the
//    model with offsets; the converged one nearest to the seed wins.
//  - any other arm (incl. prismatic and redundant ones): damped least squares
//    (Levenberg-Marquardt) from the seed, then from seeded random restarts.
// The pose error is (t - t*, rotation vector of R R*^T) in base coordinates;
// converged means both norms below `tolerance` (m, rad).
#pragma once

#include <cstdint>
#include <vector>

#include "robocal/rigid3.h"
#include "robocal/robot_model.h"
#include "robocal/status.h"

namespace robocal {

struct InverseKinematicsOptions {
  double tolerance = 1e-12;      // on |t - t*| [m] and the rotation angle [rad]
  int max_iterations = 100;      // per start
  int restarts = 20;             // random starts after the seed (general solver)
  double prismatic_range = 1.0;  // [m] random prismatic starts: seed +- range
  std::uint32_t random_seed = 1;
};

// True when the nominal model has the UR structure above (tolerance 1e-9).
bool IsUrLike(const RobotModel& robot);

// All (up to 8) analytic solutions of the nominal UR-like model, joint
// readings in (-pi, pi]. Empty when the target is out of reach. Wrist
// singularity (sin theta5 = 0): theta6 is taken as `theta6_at_singularity`.
// Derivation in docs/kinematics.md.
std::vector<std::vector<double>> UrInverseKinematics(const RobotModel& robot,
                                                     const Rigid3d& T_b_t,
                                                     double theta6_at_singularity = 0.0);

// Levenberg-Marquardt on the model with offsets from `start`. Error when not
// converged to options.tolerance within options.max_iterations.
StatusOr<std::vector<double>> RefineInverseKinematics(const RobotModel& robot,
                                                      const std::vector<double>& offsets,
                                                      const Rigid3d& T_b_t_target,
                                                      const std::vector<double>& start,
                                                      const InverseKinematicsOptions& options = {});

// The solver described at the top. `offsets` may be empty (nominal model);
// `seed` has NumJoints() entries. Revolute results are the 2 pi-equivalent
// nearest to the seed. Error ("not reachable ...") when no start converges.
StatusOr<std::vector<double>> SolveInverseKinematics(const RobotModel& robot,
                                                     const std::vector<double>& offsets,
                                                     const Rigid3d& T_b_t_target,
                                                     const std::vector<double>& seed,
                                                     const InverseKinematicsOptions& options = {});

}  // namespace robocal
