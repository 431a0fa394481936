// The one grammar of parameter names (docs/conventions.md "Parameter names"),
// parsed and formatted here and nowhere else.
//
//   name      := block "." component
//   block     := kind [ index ]
//   kind      := [a-z_]+ ( "_" | [a-z] )       e.g. joint, hand_eye, world_base, camera
//   index     := digits                        "joint2"       (1-based: joints)
//              | "[" digits "]"                "world_base[0]" (0-based: stations)
//   component := [A-Za-z0-9_.]+                "theta", "tx", "c", "cyclic2.a"
//
// Examples: joint2.theta, hand_eye.tx, world_base[1].gamma, camera.kappa.
// Indices have at most kMaxNameIndexDigits digits, so that a typo such as
// "joint99999999999.d" is refused by the grammar and never overflows.
#pragma once

#include <string>

namespace robocal {

constexpr int kMaxNameIndexDigits = 4;

struct ParameterName {
  enum class IndexStyle { kNone, kSuffix, kBracket };
  std::string kind;                      // "joint", "world_base", ...
  IndexStyle index_style = IndexStyle::kNone;
  int index = -1;                        // as written (joint2 -> 2, world_base[0] -> 0); -1 if none
  std::string component;                 // "theta", "tx", "cyclic2.a"

  // "joint2", "world_base[0]", "hand_eye": the block part of the name.
  std::string Block() const;
  // The whole name: Block() + "." + component.
  std::string Full() const;
};

// Parses `text` by the grammar above; false (and *name untouched) when it does
// not match. Whether the kind, index and component exist in a given system is
// decided by the parameter-block registry (parameter_blocks.h), not here.
bool ParseParameterName(const std::string& text, ParameterName* name);

// The kind a name is written for and the style of index right after it, read
// from its first characters only, so also for names that do not parse:
// "joint2.theta", "joint2" and "joint99999.d" are all written for kind "joint"
// with a suffix index, "world_base[x" for "world_base" with a bracket one.
// Only kind and index_style are set. Lets a caller claim the names of its kind
// and report a malformed one in its own terms (parameter_selection.h).
ParameterName ParameterNamePrefix(const std::string& text);

// The three formatted forms.
std::string FormatParameterName(const std::string& kind, const std::string& component);
std::string FormatSuffixIndexedName(const std::string& kind, int index,
                                    const std::string& component);
std::string FormatBracketIndexedName(const std::string& kind, int index,
                                     const std::string& component);

}  // namespace robocal
