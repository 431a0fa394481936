// Conversion of a serial chain (serial_chain.h, e.g. read from URDF) into the
// nominal DHHM model of robot_model.h (paper Section 3.2, eq. 5;
// docs/kinematics.md "Robots from URDF").
//
// Frame 0 is the chain's root link, frame n its tip link, so that for every
// reading q
//   ForwardKinematics(robot, q) = ChainForwardKinematics(chain, q).
// Frame i (i < n) has its z axis on the axis of joint i+1; it follows from
// frame i-1 by eq. (5) at reading 0, T_{i-1}_{i} = R_z(theta~) T_z(d~) T_x(a~) R_x(alpha~) R_y(beta~):
//  - axes i and i+1 not parallel (|sin| >= kParallelAxesTolerance): classic DH,
//    x_i along the common normal, beta~ = 0;
//  - nearly or exactly parallel (the alpha~ ~ 0 rule): Hayati's form, d~ = 0,
//    frame i's origin where axis i+1 meets the plane through frame i-1's
//    origin normal to axis i, the tilt in alpha~ and beta~.
// The base and the tip must fit the model: joint 1 turns (slides) about the
// root's +z axis (a revolute axis 1 through the root's origin), and the tip
// frame must be a DHHM frame of the last axis (any frame on the axis is;
// off the axis its y axis must be normal to the common normal).
#pragma once

#include <string>
#include <vector>

#include "robocal/robot_model.h"
#include "robocal/serial_chain.h"
#include "robocal/status.h"

namespace robocal {

// Nominal joints of `chain` (theta~ and d~ at reading 0, limits carried over).
// Errors name `file_for_messages`, the joint and the expectation.
StatusOr<std::vector<NominalJoint>> DhhmFromSerialChain(const SerialChain& chain,
                                                        const std::string& file_for_messages);

}  // namespace robocal
