// A plain CSV of joint readings and tracker measurements (issue 22 item 4),
// read into a metrology dataset; `robocal import metrology-csv` writes it as
// a robocal-metrology file (docs/dataset-format.md "Metrology CSV").
//
//   # robocal-metrology-csv 1
//   # robot: ur5e                         (a share/robots name or a file; or --robot)
//   # kind: tracker_points                (or tracker_6dof)
//   # joints: deg                         (deg: revolute deg, prismatic mm; or rad: SI)
//   # positions: mm                       (mm or m)
//   # sigma_range_mm: 0.0075              (tracker_points: with sigma_angle_urad,
//   # sigma_angle_urad: 3                  or sigma_xyz_mm: sx sy sz)
//   # reflectors: r1 r2 r3                (tracker_points)
//   # start_mm.r1: 0 0 120                (optional start value of a reflector offset)
//   capture,station,j1,j2,j3,j4,j5,j6,reflector,x,y,z
//   0,0,10.0,-90.0,90.0,-90.0,-90.0,0.0,r1,2010.112,510.3,305.9
//
// tracker_6dof: sigma_position_mm, sigma_rotation_deg; columns x, y, z, qw,
// qx, qy, qz (the body pose T_w_s, unit quaternion) instead of reflector, x, y, z.
// Columns may come in any order; j1..jn, x, y, z are required, capture (rows
// of one capture share it; default: each row its own), station (default 0)
// and time_s are optional, and unknown columns are an error. Every error
// names the file, the line and the column.
#pragma once

#include <string>

#include "metrology_dataset.h"
#include "robocal/status.h"

namespace robocal::metrology {

// `robot_override` (a name or a file; may be empty) replaces the header's robot.
StatusOr<MetrologyDataset> ReadMetrologyCsv(const std::string& path,
                                            const std::string& robot_override = "");

}  // namespace robocal::metrology
