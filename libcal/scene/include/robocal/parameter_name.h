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

// The three formatted forms.
std::string FormatParameterName(const std::string& kind, const std::string& component);
std::string FormatSuffixIndexedName(const std::string& kind, int index,
                                    const std::string& component);
std::string FormatBracketIndexedName(const std::string& kind, int index,
                                     const std::string& component);

}  // namespace robocal
