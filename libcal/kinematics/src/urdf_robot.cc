#include "robocal/urdf_robot.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>

#include <tinyxml2.h>
#include <Eigen/Geometry>

#include "robocal/dhhm_conversion.h"
#include "robocal/file_io.h"

namespace robocal {
namespace {

using tinyxml2::XMLElement;

struct UrdfJoint {
  std::string name, type, parent, child;
  int line = 0;
  Rigid3d origin = Rigid3d::Identity();  // T_parent_joint
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // the URDF default
  bool has_limits = false;
  double lower = 0.0, upper = 0.0;
  std::string mimicked;  // <mimic joint="..."> or ""
  double mimic_multiplier = 1.0, mimic_offset = 0.0;  // the URDF defaults
};

// "<file>: line N: <what>: <message>".
class Where {
 public:
  Where(std::string file, const XMLElement* element, std::string what)
      : file_(std::move(file)), line_(element ? element->GetLineNum() : 0), what_(std::move(what)) {}
  Status Error(const std::string& message) const {
    return Status::Error(file_ + ": line " + std::to_string(line_) + ": " + what_ + ": " + message);
  }

 private:
  std::string file_;
  int line_;
  std::string what_;
};

// Whitespace-separated finite numbers, exactly `count` of them.
Status ReadNumbers(const char* text, int count, const Where& where, double* out) {
  const std::string expected = "expected " + std::to_string(count) + " number" + (count > 1 ? "s" : "");
  if (text == nullptr) return where.Error(expected + ", got nothing");
  const char* p = text;
  int read = 0;
  while (true) {
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
    if (*p == '\0') break;
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(p, &end);
    if (end == p || errno == ERANGE || !std::isfinite(value) || read == count ||
        (*end != '\0' && *end != ' ' && *end != '\t' && *end != '\n' && *end != '\r')) {
      return where.Error(expected + ", got \"" + std::string(text) + "\"");
    }
    out[read++] = value;
    p = end;
  }
  if (read != count) return where.Error(expected + ", got \"" + std::string(text) + "\"");
  return Status::Ok();
}

// A required attribute that is a non-empty string.
Status ReadName(const XMLElement* element, const char* attribute, const Where& where, std::string* out) {
  const char* value = element ? element->Attribute(attribute) : nullptr;
  if (value == nullptr || *value == '\0') {
    return where.Error(std::string("expected a non-empty attribute ") + attribute);
  }
  *out = value;
  return Status::Ok();
}

// <origin xyz="x y z" rpy="r p y"/>: T = Trans(xyz) * R_z(y) R_y(p) R_x(r) (URDF's fixed-axis rpy).
Status ReadOrigin(const XMLElement* joint, const std::string& file, const std::string& what, Rigid3d* out) {
  const XMLElement* origin = joint->FirstChildElement("origin");
  if (origin == nullptr) return Status::Ok();
  double xyz[3] = {0, 0, 0}, rpy[3] = {0, 0, 0};
  if (origin->Attribute("xyz")) {
    ROBOCAL_RETURN_IF_ERROR(ReadNumbers(origin->Attribute("xyz"), 3, Where(file, origin, what + ": <origin xyz>"), xyz));
  }
  if (origin->Attribute("rpy")) {
    ROBOCAL_RETURN_IF_ERROR(ReadNumbers(origin->Attribute("rpy"), 3, Where(file, origin, what + ": <origin rpy>"), rpy));
  }
  *out = Rigid3d((RotationZ(rpy[2]) * RotationY(rpy[1]) * RotationX(rpy[0])).rotation,
                 Eigen::Vector3d(xyz[0], xyz[1], xyz[2]));
  return Status::Ok();
}

Status ReadJoint(const XMLElement* element, const std::string& file, UrdfJoint* joint) {
  joint->line = element->GetLineNum();
  ROBOCAL_RETURN_IF_ERROR(ReadName(element, "name", Where(file, element, "<joint>"), &joint->name));
  const std::string what = "joint \"" + joint->name + "\"";
  const Where here(file, element, what);
  ROBOCAL_RETURN_IF_ERROR(ReadName(element, "type", here, &joint->type));
  static const std::set<std::string> kTypes = {"fixed", "revolute", "continuous", "prismatic",
                                               "floating", "planar"};
  if (kTypes.count(joint->type) == 0) {
    return here.Error("expected type fixed, revolute, continuous, prismatic, floating or planar, got \"" +
                      joint->type + "\"");
  }
  const XMLElement* parent = element->FirstChildElement("parent");
  const XMLElement* child = element->FirstChildElement("child");
  if (parent == nullptr || child == nullptr) return here.Error("expected <parent link> and <child link>");
  ROBOCAL_RETURN_IF_ERROR(ReadName(parent, "link", Where(file, parent, what + ": <parent>"), &joint->parent));
  ROBOCAL_RETURN_IF_ERROR(ReadName(child, "link", Where(file, child, what + ": <child>"), &joint->child));
  ROBOCAL_RETURN_IF_ERROR(ReadOrigin(element, file, what, &joint->origin));
  const XMLElement* axis = element->FirstChildElement("axis");
  if (axis != nullptr && joint->type != "fixed" && joint->type != "floating") {  // ignored there
    const Where at(file, axis, what + ": <axis xyz>");
    double xyz[3];
    ROBOCAL_RETURN_IF_ERROR(ReadNumbers(axis->Attribute("xyz"), 3, at, xyz));
    const Eigen::Vector3d v(xyz[0], xyz[1], xyz[2]);
    if (v.norm() < 1e-9) return at.Error("expected a non-zero direction");
    joint->axis = v.normalized();
  }
  const XMLElement* limit = element->FirstChildElement("limit");
  if (joint->type == "revolute" || joint->type == "prismatic") {
    const Where at(file, limit ? limit : element, what + ": <limit>");
    if (limit == nullptr) return at.Error("expected <limit lower=\"...\" upper=\"...\"> on a " + joint->type + " joint");
    double lower = 0.0, upper = 0.0;  // the URDF defaults
    if (limit->Attribute("lower")) {
      ROBOCAL_RETURN_IF_ERROR(ReadNumbers(limit->Attribute("lower"), 1, Where(file, limit, what + ": <limit lower>"), &lower));
    }
    if (limit->Attribute("upper")) {
      ROBOCAL_RETURN_IF_ERROR(ReadNumbers(limit->Attribute("upper"), 1, Where(file, limit, what + ": <limit upper>"), &upper));
    }
    if (!(lower < upper)) return at.Error("expected lower < upper, got [" + std::to_string(lower) + ", " + std::to_string(upper) + "]");
    joint->has_limits = true;
    joint->lower = lower;
    joint->upper = upper;
  }
  if (const XMLElement* mimic = element->FirstChildElement("mimic")) {
    ROBOCAL_RETURN_IF_ERROR(ReadName(mimic, "joint", Where(file, mimic, what + ": <mimic>"), &joint->mimicked));
    if (mimic->Attribute("multiplier")) {
      ROBOCAL_RETURN_IF_ERROR(ReadNumbers(mimic->Attribute("multiplier"), 1,
                                          Where(file, mimic, what + ": <mimic multiplier>"), &joint->mimic_multiplier));
    }
    if (mimic->Attribute("offset")) {
      ROBOCAL_RETURN_IF_ERROR(ReadNumbers(mimic->Attribute("offset"), 1,
                                          Where(file, mimic, what + ": <mimic offset>"), &joint->mimic_offset));
    }
  }
  return Status::Ok();
}

// The joints from the root to `tip` (root first), following each link's parent joint.
StatusOr<std::vector<const UrdfJoint*>> ChainToTip(const std::map<std::string, UrdfJoint>& by_child,
                                                   const std::string& tip) {
  std::vector<const UrdfJoint*> chain;
  std::string link = tip;
  for (auto it = by_child.find(link); it != by_child.end(); it = by_child.find(link)) {
    chain.insert(chain.begin(), &it->second);
    link = it->second.parent;
    if (chain.size() > by_child.size()) return Status::Error("the joints form a cycle through link \"" + link + "\"");
  }
  return chain;
}

// The index in chain.joints of the joint a mimic joint follows: a moving
// joint of the chain that is no mimic joint itself.
Status FollowedJoint(const SerialChain& chain, const UrdfJoint& joint,
                     const std::map<std::string, const UrdfJoint*>& by_name, const std::string& what, int* index) {
  const std::string mimic = what + ": <mimic joint=\"" + joint.mimicked + "\">: ";
  for (size_t k = 0; k < chain.joints.size(); ++k) {
    if (chain.joints[k].name != joint.mimicked) continue;
    if (!by_name.at(joint.mimicked)->mimicked.empty()) {
      return Status::Error(mimic + "expected a joint with its own reading, got a mimic joint "
                           "(chains of mimic joints are not supported)");
    }
    *index = static_cast<int>(k);
    return Status::Ok();
  }
  return Status::Error(mimic + "expected a moving joint of the chain \"" + chain.root_link + "\" -> \"" +
                       chain.tip_link + "\"" + (by_name.count(joint.mimicked) ? "" : " (no joint of this name)"));
}

// The coupling of the mimic joints (robot_model.h JointCoupling): the joints
// with their own reading give the readings, in chain order; for those
//   q_j = r_k   (C_jk = 1),
// for a mimic joint j following joint i (reading k)
//   q_j = multiplier * r_k + offset   (C_jk = multiplier, q0_j = offset).
// No mimic joint: no coupling.
JointCoupling CouplingFromMimics(const SerialChain& chain) {
  JointCoupling coupling;
  const int n = static_cast<int>(chain.joints.size());
  std::vector<int> reading_of(static_cast<size_t>(n), -1);
  for (int j = 0; j < n; ++j) {
    if (chain.joints[static_cast<size_t>(j)].mimic_of >= 0) continue;
    reading_of[static_cast<size_t>(j)] = coupling.NumReadings();
    coupling.reading_joints.push_back(j);
  }
  const int m = coupling.NumReadings();
  if (m == n) return JointCoupling();
  coupling.matrix.assign(static_cast<size_t>(n * m), 0.0);
  coupling.offset.assign(static_cast<size_t>(n), 0.0);
  for (int j = 0; j < n; ++j) {
    const ChainJoint& joint = chain.joints[static_cast<size_t>(j)];
    if (joint.mimic_of < 0) {
      coupling.matrix[static_cast<size_t>(j * m + reading_of[static_cast<size_t>(j)])] = 1.0;
    } else {
      coupling.matrix[static_cast<size_t>(j * m + reading_of[static_cast<size_t>(joint.mimic_of)])] = joint.mimic_multiplier;
      coupling.offset[static_cast<size_t>(j)] = joint.mimic_offset;
    }
  }
  return coupling;
}

}  // namespace

bool IsUrdfPath(const std::string& path) {
  const std::string suffix = ".urdf";
  return path.size() >= suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
}

StatusOr<SerialChain> SerialChainFromUrdfText(const std::string& text, const std::string& file,
                                              const std::string& tip_link) {
  tinyxml2::XMLDocument document;
  if (document.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
    std::string message = document.ErrorStr() ? document.ErrorStr() : "parse error";
    for (char& c : message) c = (c == '\n' || c == '\r') ? ' ' : c;
    return Status::Error(file + ": not valid XML: " + message);
  }
  const XMLElement* robot = document.RootElement();
  if (robot == nullptr || std::string(robot->Name()) != "robot") {
    return Where(file, robot, "root element").Error("expected <robot name=\"...\">");
  }
  SerialChain chain;
  ROBOCAL_RETURN_IF_ERROR(ReadName(robot, "name", Where(file, robot, "<robot>"), &chain.name));
  std::set<std::string> links;
  for (const XMLElement* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
    std::string name;
    const Where here(file, e, "<link>");
    ROBOCAL_RETURN_IF_ERROR(ReadName(e, "name", here, &name));
    if (!links.insert(name).second) return here.Error("link \"" + name + "\" is defined twice");
  }
  std::map<std::string, UrdfJoint> by_child;
  std::map<std::string, const UrdfJoint*> by_name;
  std::set<std::string> parents;
  for (const XMLElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    UrdfJoint joint;
    ROBOCAL_RETURN_IF_ERROR(ReadJoint(e, file, &joint));
    const Where here(file, e, "joint \"" + joint.name + "\"");
    for (const std::string& link : {joint.parent, joint.child}) {
      if (links.count(link) == 0) return here.Error("expected an existing link, got \"" + link + "\"");
    }
    if (by_child.count(joint.child)) {
      return here.Error("link \"" + joint.child + "\" is already the child of joint \"" +
                        by_child[joint.child].name + "\" (a URDF is a tree)");
    }
    parents.insert(joint.parent);
    const std::string child = joint.child;
    by_child.emplace(child, std::move(joint));
    const UrdfJoint& stored = by_child[child];
    if (!by_name.emplace(stored.name, &stored).second) return here.Error("a second joint of this name");
  }
  if (links.empty()) return Where(file, robot, "<robot>").Error("expected at least one <link>");
  std::vector<std::string> roots, leaves;
  for (const std::string& link : links) {
    if (by_child.count(link) == 0) roots.push_back(link);
    if (parents.count(link) == 0) leaves.push_back(link);
  }
  auto list = [](const std::vector<std::string>& names) {
    std::string out;
    for (const std::string& n : names) out += (out.empty() ? "\"" : ", \"") + n + "\"";
    return out;
  };
  if (roots.size() != 1) {
    return Status::Error(file + ": expected one root link (a link that is no joint's child), got " +
                         std::to_string(roots.size()) + (roots.empty() ? "" : ": " + list(roots)));
  }
  chain.root_link = roots.front();
  if (tip_link.empty()) {
    if (leaves.size() != 1) {
      return Status::Error(file + ": the tree has " + std::to_string(leaves.size()) + " leaf links (" +
                           list(leaves) + "): give the tip, e.g. {\"urdf\": \"" + file +
                           "\", \"tip_link\": \"" + leaves.front() + "\"}");
    }
    chain.tip_link = leaves.front();
  } else {
    if (links.count(tip_link) == 0) {
      return Status::Error(file + ": tip_link \"" + tip_link + "\": expected a link of the file");
    }
    chain.tip_link = tip_link;
  }
  StatusOr<std::vector<const UrdfJoint*>> path = ChainToTip(by_child, chain.tip_link);
  if (!path.ok()) return path.status().WithPrefix(file + ": ");
  Rigid3d fixed = Rigid3d::Identity();  // fixed joints since the last moving joint
  std::vector<std::pair<size_t, const UrdfJoint*>> mimics;  // (index in chain.joints, joint)
  for (const UrdfJoint* joint : *path) {
    const std::string what = file + ": line " + std::to_string(joint->line) + ": joint \"" + joint->name + "\"";
    if (joint->type == "floating" || joint->type == "planar") {
      return Status::Error(what + ": expected a fixed, revolute, continuous or prismatic joint on the chain \"" +
                           chain.root_link + "\" -> \"" + chain.tip_link + "\", got " + joint->type);
    }
    fixed = fixed * joint->origin;
    if (joint->type == "fixed") continue;
    ChainJoint moving;
    moving.name = joint->name;
    moving.type = joint->type == "prismatic" ? JointType::kPrismatic : JointType::kRevolute;
    moving.T_previous_joint = fixed;
    moving.axis = joint->axis;
    moving.has_limits = joint->has_limits;
    moving.q_min = joint->lower;
    moving.q_max = joint->upper;
    if (!joint->mimicked.empty()) mimics.emplace_back(chain.joints.size(), joint);
    chain.joints.push_back(moving);
    fixed = Rigid3d::Identity();
  }
  chain.T_last_tip = fixed;
  for (const auto& [index, joint] : mimics) {
    const std::string what = file + ": line " + std::to_string(joint->line) + ": joint \"" + joint->name + "\"";
    ChainJoint& moving = chain.joints[index];
    ROBOCAL_RETURN_IF_ERROR(FollowedJoint(chain, *joint, by_name, what, &moving.mimic_of));
    moving.mimic_multiplier = joint->mimic_multiplier;
    moving.mimic_offset = joint->mimic_offset;
  }
  if (chain.joints.empty() || chain.joints.size() > static_cast<size_t>(kMaxJoints)) {
    return Status::Error(file + ": the chain \"" + chain.root_link + "\" -> \"" + chain.tip_link + "\" has " +
                         std::to_string(chain.joints.size()) + " moving joints: expected 1 to " +
                         std::to_string(kMaxJoints));
  }
  return chain;
}

StatusOr<RobotModel> RobotModelFromUrdfText(const std::string& text, const std::string& file,
                                            const std::string& tip_link) {
  StatusOr<SerialChain> chain = SerialChainFromUrdfText(text, file, tip_link);
  if (!chain.ok()) return chain.status();
  StatusOr<std::vector<NominalJoint>> joints = DhhmFromSerialChain(*chain, file);
  if (!joints.ok()) return joints.status();
  RobotModel robot;
  robot.name = chain->name;
  robot.joints = std::move(joints).value();
  robot.coupling = CouplingFromMimics(*chain);
  return robot;
}

StatusOr<RobotModel> LoadUrdfRobot(const std::string& path, const std::string& tip_link) {
  const StatusOr<std::string> text = ReadTextFile(path);
  if (!text.ok()) return text.status();
  return RobotModelFromUrdfText(*text, path, tip_link);
}

}  // namespace robocal
