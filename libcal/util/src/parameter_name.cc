#include "robocal/parameter_name.h"

#include <cctype>

namespace robocal {
namespace {

bool IsKindChar(char ch) { return (ch >= 'a' && ch <= 'z') || ch == '_'; }
bool IsDigit(char ch) { return ch >= '0' && ch <= '9'; }
bool IsComponentChar(char ch) {
  return std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '_' || ch == '.';
}

// Parses digits [begin, end) into *value; at most kMaxNameIndexDigits of them.
bool ParseDigits(const std::string& text, size_t begin, size_t end, int* value) {
  if (end <= begin || end - begin > static_cast<size_t>(kMaxNameIndexDigits)) return false;
  int result = 0;
  for (size_t k = begin; k < end; ++k) {
    if (!IsDigit(text[k])) return false;
    result = 10 * result + (text[k] - '0');
  }
  *value = result;
  return true;
}

// End of the kind at the start of `text` (0: no kind).
size_t KindEnd(const std::string& text) {
  size_t k = 0;
  while (k < text.size() && IsKindChar(text[k])) ++k;
  return k;
}

}  // namespace

std::string ParameterName::Block() const {
  switch (index_style) {
    case IndexStyle::kNone: return kind;
    case IndexStyle::kSuffix: return kind + std::to_string(index);
    case IndexStyle::kBracket: return kind + "[" + std::to_string(index) + "]";
  }
  return kind;
}

std::string ParameterName::Full() const { return Block() + "." + component; }

ParameterName ParameterNamePrefix(const std::string& text) {
  ParameterName prefix;
  const size_t k = KindEnd(text);
  prefix.kind = text.substr(0, k);
  if (k > 0 && k < text.size() && IsDigit(text[k])) {
    prefix.index_style = ParameterName::IndexStyle::kSuffix;
  } else if (k > 0 && k < text.size() && text[k] == '[') {
    prefix.index_style = ParameterName::IndexStyle::kBracket;
  }
  return prefix;
}

bool ParseParameterName(const std::string& text, ParameterName* name) {
  size_t k = KindEnd(text);
  if (k == 0) return false;
  ParameterName parsed;
  parsed.kind = text.substr(0, k);
  if (k < text.size() && IsDigit(text[k])) {
    const size_t begin = k;
    while (k < text.size() && IsDigit(text[k])) ++k;
    if (!ParseDigits(text, begin, k, &parsed.index)) return false;
    parsed.index_style = ParameterName::IndexStyle::kSuffix;
  } else if (k < text.size() && text[k] == '[') {
    const size_t close = text.find(']', k);
    if (close == std::string::npos || !ParseDigits(text, k + 1, close, &parsed.index)) return false;
    parsed.index_style = ParameterName::IndexStyle::kBracket;
    k = close + 1;
  }
  if (k >= text.size() || text[k] != '.') return false;
  parsed.component = text.substr(k + 1);
  if (parsed.component.empty() || parsed.component.front() == '.' ||
      parsed.component.back() == '.') {
    return false;
  }
  for (char ch : parsed.component) {
    if (!IsComponentChar(ch)) return false;
  }
  *name = std::move(parsed);
  return true;
}

std::string FormatParameterName(const std::string& kind, const std::string& component) {
  return kind + "." + component;
}

std::string FormatSuffixIndexedName(const std::string& kind, int index,
                                    const std::string& component) {
  return kind + std::to_string(index) + "." + component;
}

std::string FormatBracketIndexedName(const std::string& kind, int index,
                                     const std::string& component) {
  return kind + "[" + std::to_string(index) + "]." + component;
}

}  // namespace robocal
