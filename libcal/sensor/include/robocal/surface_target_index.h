// The SurfaceIndex (surface_index.h) of a SurfaceTarget: its triangles with
// the face each belongs to, the faces' planes and which are used for
// calibration. The one way the simulator, the adjustment and the matching
// build their point-to-face queries from a target.
#pragma once

#include "robocal/surface_index.h"
#include "robocal/target_model.h"

namespace robocal {

SurfaceIndex MakeSurfaceIndex(const SurfaceTarget& target);

}  // namespace robocal
