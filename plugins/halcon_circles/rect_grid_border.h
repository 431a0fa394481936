// Identification of the rect grid when its origin dot is not among the
// complete marks: cut by the image border or outside the image
// (docs/targets.md "Origin dot at the image border"). Geometry only, never a
// guess:
//  1. a lattice over the complete dots, grown from a dot with four
//     neighbours in a '+', in the coordinates v of a virtual grid large
//     enough for every placement; the handedness of `front` fixes the sense
//     of its axes, as for the origin dot;
//  2. every placement of the plate's grid over it, g = R_k v + t: a rotation
//     by k * 90 deg (k = 0..3) and every shift t that keeps all dots on the
//     grid, 0 <= g < (cols, rows);
//  3. each placement predicts each plate dot in the image: the circle of the
//     dot's radius mapped by a homography (plane -> image) through the
//     nearest identified dots, shrunk by the offset between the dots' region
//     areas and their predicted areas, and clipped to the image. A dot
//     predicted completely inside with no dot there refutes the placement
//     (a wrong shift leaves a row or column empty). At each grid corner the
//     dark region there (a complete dot, or a region cut by the border) is
//     compared with the predicted areas inside the image of a small dot A_s
//     and of the origin dot A_o: origin-sized (nearer A_o than A_s in log,
//     within 0.6-1.6 A_o, A_o >= 1.5 A_s) at the placement's origin corner
//     supports it; origin-sized at another corner, or small-sized or nothing
//     at its origin corner refutes it; a corner outside the image, or cut so
//     far that A_o and A_s cannot be told apart, says nothing;
//  4. one supported placement and no other unrefuted one: identified by the
//     cut origin dot. None supported and exactly one unrefuted: identified by
//     the geometry (the other corners are in view and small). Otherwise
//     "origin dot not visible" (several placements fit), or no placement fits.
// Regions cut by the border are never observations (their centres are
// biased); they only take part in the decision.
#pragma once

#include <vector>

#include "circle_target.h"
#include "identification.h"
#include "mark_extraction.h"

namespace robocal::circles {

Identification IdentifyRectGridAtBorder(const CirclePlate& plate, const std::vector<ImageMark>& marks,
                                        const std::vector<BorderRegion>& border_regions, int image_width,
                                        int image_height);

// Area of the polygon clipped to the box [x0, x1] x [y0, y1] (Sutherland-
// Hodgman, then the shoelace formula), and the clipped polygon's centroid.
double ClippedPolygonArea(const std::vector<Eigen::Vector2d>& polygon, double x0, double y0, double x1,
                          double y1, Eigen::Vector2d* centroid = nullptr);

}  // namespace robocal::circles
