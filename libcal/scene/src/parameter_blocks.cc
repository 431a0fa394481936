#include "robocal/parameter_blocks.h"

#include <cstdio>
#include <cstdlib>
#include <set>

#include "robocal/parameter_name.h"

namespace robocal {

std::vector<ParameterBlock> ExtensionBlockKind::Blocks(SystemState* state) const {
  ROBOCAL_CHECK(state != nullptr, "null state");
  const auto found = state->extensions.find(Name());
  if (found == state->extensions.end()) return {};
  const std::vector<BlockParameterInfo> layout = Layout(*state);
  ROBOCAL_CHECK(found->second.size() == layout.size(),
                "extension " << Name() << " holds " << found->second.size() << " values, its layout "
                             << layout.size());
  ParameterBlock block;
  block.kind = Name();
  block.label = Name();
  block.values = found->second.data();
  for (const BlockParameterInfo& info : layout) {
    block.names.push_back(FormatParameterName(Name(), info.component));
    block.units.push_back(info.unit);
    block.lower.push_back(info.lower);
    block.upper.push_back(info.upper);
  }
  return {block};
}

std::vector<bool> ExtensionBlockKind::FreeByDefault(const SystemState& /*state*/,
                                                    const ParameterBlock& block) const {
  return std::vector<bool>(static_cast<size_t>(block.Size()), true);
}

ParameterBlockRegistry::ParameterBlockRegistry() {
  for (std::unique_ptr<ParameterBlockKind>& kind : internal::BuiltinParameterBlockKinds()) {
    kinds_.push_back(std::move(kind));
  }
}

ParameterBlockRegistry& ParameterBlockRegistry::Global() {
  static ParameterBlockRegistry registry;
  return registry;
}

Status ParameterBlockRegistry::Register(std::unique_ptr<ParameterBlockKind> kind) {
  ROBOCAL_CHECK(kind != nullptr, "null block kind");
  const std::string name = kind->Name();
  ParameterName parsed;
  if (!ParseParameterName(name + ".x", &parsed) || parsed.kind != name) {
    return Status::Error("parameter block kind \"" + name +
                         "\": expected a name of lower-case letters and '_'");
  }
  if (Find(name) != nullptr) {
    return Status::Error("parameter block kind \"" + name + "\" is registered twice");
  }
  kinds_.push_back(std::move(kind));
  return Status::Ok();
}

const ParameterBlockKind* ParameterBlockRegistry::Find(const std::string& name) const {
  for (const std::unique_ptr<ParameterBlockKind>& kind : kinds_) {
    if (kind->Name() == name) return kind.get();
  }
  return nullptr;
}

std::vector<ParameterBlock> ParameterBlocksOf(SystemState* state) {
  std::vector<ParameterBlock> blocks;
  for (const auto& kind : ParameterBlockRegistry::Global().Kinds()) {
    for (ParameterBlock& block : kind->Blocks(state)) blocks.push_back(std::move(block));
  }
  return blocks;
}

std::map<std::string, std::pair<double, double>> ParameterRangesOf(SystemState* state) {
  std::map<std::string, std::pair<double, double>> ranges;
  for (const ParameterBlock& block : ParameterBlocksOf(state)) {
    for (size_t k = 0; k < block.names.size(); ++k) {
      ranges[block.names[k]] = {block.lower[k], block.upper[k]};
    }
  }
  return ranges;
}

const ParameterBlockKind& KindOf(const ParameterBlock& block) {
  const ParameterBlockKind* kind = ParameterBlockRegistry::Global().Find(block.kind);
  ROBOCAL_CHECK(kind != nullptr, "block " << block.label << " of unregistered kind " << block.kind);
  return *kind;
}

Status EnableExtensionBlock(const std::string& name, SystemState* state) {
  ROBOCAL_CHECK(state != nullptr, "null state");
  const auto* kind =
      dynamic_cast<const ExtensionBlockKind*>(ParameterBlockRegistry::Global().Find(name));
  if (kind == nullptr) {
    return Status::Error("unknown model extension \"" + name + "\"");
  }
  const size_t size = kind->Layout(*state).size();
  std::vector<double>& values = state->extensions[name];
  if (values.size() != size) values.assign(size, 0.0);
  return Status::Ok();
}

std::vector<std::string> DefaultFreeParameterNames(const SystemState& state, bool with_offsets) {
  SystemState copy = state;
  std::vector<std::string> names;
  for (const ParameterBlock& block : ParameterBlocksOf(&copy)) {
    if (!with_offsets && block.kind == "joint") continue;
    const std::vector<bool> free = KindOf(block).FreeByDefault(copy, block);
    for (int k = 0; k < block.Size(); ++k) {
      if (free[static_cast<size_t>(k)]) names.push_back(block.names[static_cast<size_t>(k)]);
    }
  }
  return names;
}

StatusOr<std::vector<std::string>> ApplyFixFree(const SystemState& state,
                                                const std::vector<std::string>& estimated,
                                                const std::vector<std::string>& fix,
                                                const std::vector<std::string>& free,
                                                const std::string& where) {
  const std::vector<NamedValue> all = FlattenState(state);
  std::set<std::string> known, chosen(estimated.begin(), estimated.end());
  for (const NamedValue& value : all) known.insert(value.name);
  const std::set<std::string> fixed(fix.begin(), fix.end());
  for (const std::vector<std::string>* names : {&fix, &free}) {
    for (const std::string& name : *names) {
      if (known.count(name) == 0) {
        return Status::Error(where + ": unknown parameter \"" + name + "\" (expected " +
                             DescribeParameterNames() + " of this system)");
      }
      if (names == &free && fixed.count(name) != 0) {
        return Status::Error(where + ": parameter \"" + name +
                             "\" is in both fix and free; expected one of them");
      }
    }
  }
  for (const std::string& name : fix) chosen.erase(name);
  for (const std::string& name : free) chosen.insert(name);
  std::vector<std::string> ordered;
  for (const NamedValue& value : all) {
    if (chosen.count(value.name) != 0) ordered.push_back(value.name);
  }
  return ordered;
}

std::string DescribeParameterNames() {
  std::string text;
  for (const auto& kind : ParameterBlockRegistry::Global().Kinds()) {
    if (!text.empty()) text += ", ";
    text += kind->NamePattern();
  }
  return text;
}

namespace internal {

BlockKindRegistrar::BlockKindRegistrar(std::unique_ptr<ParameterBlockKind> kind) {
  const std::string name = kind->Name();
  const Status status = ParameterBlockRegistry::Global().Register(std::move(kind));
  if (!status.ok()) {
    // A programming error found at start-up, before main().
    std::fprintf(stderr, "robocal: %s\n", status.message().c_str());
    std::abort();
  }
}

}  // namespace internal
}  // namespace robocal
