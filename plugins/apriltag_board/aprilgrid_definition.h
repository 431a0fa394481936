// The AprilGrid definition: Kalibr's target YAML, or the same keys in JSON
// (docs/targets-apriltag.md).
//
//   target_type: 'aprilgrid'   # required
//   tagCols: 6                 # tags along x (columns)
//   tagRows: 6                 # tags along y (rows)
//   tagSize: 0.088             # edge of a tag's black square [m]
//   tagSpacing: 0.3            # gap between tags / tagSize (ratio)
//   codeOffset: 0              # optional: id of tag 0 (several boards in one scene)
//   plateMargin: 0.044         # optional: white border around the grid [m], default tagSize / 2
//   quadDecimate: 1.0          # optional: libapriltag quad_decimate (speed vs. recall)
//   plugin: apriltag_board     # optional (JSON definitions for `robocal detect` carry it)
//   name, description          # optional free text
#pragma once

#include <string>

#include "robocal/status.h"

namespace robocal::apriltag_board {

struct AprilGridDefinition {
  int tag_cols = 0;
  int tag_rows = 0;
  double tag_size = 0.0;     // m
  double tag_spacing = 0.0;  // ratio gap / tag_size
  int code_offset = 0;
  double plate_margin = -1.0;  // m; negative = tag_size / 2
  double quad_decimate = 1.0;

  int NumTags() const { return tag_cols * tag_rows; }
  double Gap() const { return tag_size * tag_spacing; }       // m
  double Pitch() const { return tag_size + Gap(); }           // m
};

// Parses the definition text. JSON when it starts with '{', otherwise the
// flat YAML subset Kalibr writes: `key: value` lines, '#' comments, optional
// quotes, a leading '---'. A JSON object {"definition_file": "x.yaml"} reads
// that file relative to base_dir instead. `source` names the text in errors,
// e.g. "aprilgrid_6x6.yaml: tagSize: expected a number > 0".
StatusOr<AprilGridDefinition> ParseAprilGridDefinition(const std::string& text,
                                                       const std::string& source,
                                                       const std::string& base_dir);

}  // namespace robocal::apriltag_board
