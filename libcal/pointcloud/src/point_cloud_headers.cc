#include "point_cloud_headers.h"

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <sstream>
#include <vector>

namespace robocal::pointcloud_internal {
namespace {

// The lines of a header, one at a time: the line's text without its end
// ("\n" or "\r\n"), its number from 1, and the offset of the byte after it
// (where the data starts once the last header line is read).
class HeaderLines {
 public:
  explicit HeaderLines(const std::string& bytes) : bytes_(bytes) {}

  // Reads the next line; false once every byte is read.
  bool Next() {
    if (end_ >= bytes_.size()) return false;
    const size_t begin = end_;
    const size_t newline = bytes_.find('\n', begin);
    const size_t stop = newline == std::string::npos ? bytes_.size() : newline;
    end_ = newline == std::string::npos ? bytes_.size() : newline + 1;
    text_.assign(bytes_, begin, stop - begin);
    if (!text_.empty() && text_.back() == '\r') text_.pop_back();
    ++number_;
    return true;
  }

  const std::string& text() const { return text_; }
  int number() const { return number_; }
  size_t end_offset() const { return end_; }

 private:
  const std::string& bytes_;
  std::string text_;
  int number_ = 0;
  size_t end_ = 0;
};

// `text` as a whole number from 0 to `max`: decimal digits only (no sign,
// no space), which strtoll would not insist on.
bool ParseWholeNumber(const std::string& text, long long max, long long* value) {
  if (text.empty() || text.size() > 19) return false;
  unsigned long long n = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return false;
    n = n * 10 + static_cast<unsigned long long>(c - '0');
  }
  if (n > static_cast<unsigned long long>(max)) return false;
  *value = static_cast<long long>(n);
  return true;
}

std::vector<std::string> WordsAfterKeyword(const std::string& line, std::string* keyword) {
  std::istringstream words(line);
  keyword->clear();
  words >> *keyword;
  std::vector<std::string> values;
  for (std::string value; words >> value;) values.push_back(value);
  return values;
}

}  // namespace

Status CheckPcdHeader(const std::string& bytes, const std::string& path) {
  static const std::set<std::string> kKeywords = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                                  "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
  size_t fields = 0, sizes = 0, types = 0, counts = 0;
  long long width = -1, height = -1, points = -1, point_step = 0;
  std::vector<long long> size_values, count_values;
  std::vector<std::string> type_values;
  std::set<std::string> seen;
  HeaderLines lines(bytes);
  while (lines.Next()) {
    const std::string& line = lines.text();
    const std::string where = path + ": PCD header line " + std::to_string(lines.number()) + ": ";
    // PCL's reader misparses a blank or indented header line (the fuzzer's
    // lone "\r" line before VERSION made it dereference null): every line
    // up to DATA starts with a keyword or a '#'.
    if (line.empty() || std::isspace(static_cast<unsigned char>(line[0])) != 0) {
      return Status::Error(where + "expected a keyword or a '#' comment at the start of the line "
                                   "(blank and indented lines are not PCD)");
    }
    if (line[0] == '#') continue;
    std::string keyword;
    const std::vector<std::string> values = WordsAfterKeyword(line, &keyword);
    // PCL's reader misreads a header with a keyword given twice or a field
    // list left empty (the fuzzer's 157 bare "SIZE" lines made it
    // dereference null).
    if (kKeywords.count(keyword) != 0 && !seen.insert(keyword).second) {
      return Status::Error(where + keyword + " given twice");
    }
    if ((keyword == "FIELDS" || keyword == "SIZE" || keyword == "TYPE" || keyword == "COUNT") &&
        values.empty()) {
      return Status::Error(where + "expected one entry per field after " + keyword);
    }
    if (keyword == "VERSION" || keyword == "VIEWPOINT") continue;
    if (keyword == "FIELDS") {
      fields = values.size();
      continue;
    }
    if (keyword == "TYPE") {
      for (const std::string& t : values) {
        if (t != "F" && t != "I" && t != "U") return Status::Error(where + "expected TYPE F, I or U");
      }
      type_values = values;
      types = values.size();
      continue;
    }
    if (keyword == "SIZE" || keyword == "COUNT") {
      std::vector<long long>& out = keyword == "SIZE" ? size_values : count_values;
      for (const std::string& v : values) {
        long long n = 0;
        if (!ParseWholeNumber(v, 1000000, &n) || n < 1) {
          return Status::Error(where + "expected positive integers after " + keyword);
        }
        out.push_back(n);
      }
      (keyword == "SIZE" ? sizes : counts) = values.size();
      continue;
    }
    if (keyword == "WIDTH" || keyword == "HEIGHT" || keyword == "POINTS") {
      long long n = 0;
      if (values.size() != 1 || !ParseWholeNumber(values[0], 2000000000LL, &n)) {
        return Status::Error(where + "expected one non-negative integer after " + keyword);
      }
      (keyword == "WIDTH" ? width : keyword == "HEIGHT" ? height : points) = n;
      continue;
    }
    if (keyword != "DATA") {
      return Status::Error(where + "expected a PCD header keyword (VERSION, FIELDS, SIZE, TYPE, "
                                   "COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA), got \"" +
                           keyword.substr(0, 40) + "\"");
    }
    if (values.size() != 1 ||
        (values[0] != "ascii" && values[0] != "binary" && values[0] != "binary_compressed")) {
      return Status::Error(where + "expected DATA ascii, binary or binary_compressed");
    }
    if (fields == 0 || sizes != fields || types != fields || (counts != 0 && counts != fields)) {
      return Status::Error(path + ": PCD header: expected FIELDS, SIZE, TYPE (and COUNT) with "
                                  "one entry per field");
    }
    // The sizes PCL has a type for (it reads any other size as garbage: the
    // fuzzer's "SIZE 3 / TYPE F" made it allocate 100 TB).
    for (size_t k = 0; k < fields; ++k) {
      const long long size = size_values[k];
      const bool is_float = type_values[k] == "F";
      const bool valid = is_float ? (size == 4 || size == 8) : (size == 1 || size == 2 || size == 4 || size == 8);
      if (!valid) {
        return Status::Error(path + ": PCD header: field " + std::to_string(k + 1) + " has TYPE " +
                             type_values[k] + " and SIZE " + std::to_string(size) + "; expected " +
                             (is_float ? "SIZE 4 or 8" : "SIZE 1, 2, 4 or 8"));
      }
    }
    if (width < 0) return Status::Error(path + ": PCD header: no WIDTH");
    if (height < 0) height = 1;
    if (points >= 0 && points != width * height) {
      return Status::Error(path + ": PCD header: POINTS is not WIDTH x HEIGHT");
    }
    for (size_t k = 0; k < fields; ++k) point_step += size_values[k] * (counts == 0 ? 1 : count_values[k]);
    const long long data = static_cast<long long>(bytes.size()) - static_cast<long long>(lines.end_offset());
    if (values[0] == "binary" && data < width * height * point_step) {
      return Status::Error(path + ": truncated (" + std::to_string(width * height) +
                           " points declared, data for " +
                           std::to_string(point_step > 0 ? data / point_step : 0) + ")");
    }
    if (values[0] == "binary_compressed") {
      if (data < 8) return Status::Error(path + ": truncated (no compressed data)");
      std::uint32_t compressed = 0;
      std::memcpy(&compressed, bytes.data() + lines.end_offset(), 4);
      if (static_cast<long long>(compressed) > data - 8) {
        return Status::Error(path + ": truncated (compressed data shorter than declared)");
      }
    }
    return Status::Ok();
  }
  return Status::Error(path + ": not a PCD file (no DATA line)");
}

// PCL's PLYReader allocates an element's rows as soon as the header ends,
// from the count the header gives (the fuzzer's "element vertex
// 4999999999999999" in a 205-byte file asked for 7.5 GB). So the counts are
// checked against the bytes after end_header first: a row takes at least
// its scalar sizes (plus one list count each) in a binary file, and at least
// two characters per property ("0 ") in an ASCII one.
Status CheckPlyHeader(const std::string& bytes, const std::string& path) {
  static const std::map<std::string, int> kScalarSize = {
      {"char", 1},  {"uchar", 1},  {"int8", 1},  {"uint8", 1},  {"short", 2},    {"ushort", 2},
      {"int16", 2}, {"uint16", 2}, {"int", 4},   {"uint", 4},   {"int32", 4},    {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  // Far beyond any file, small enough that count x row bytes stays exact
  // in a long double.
  constexpr long long kMaxRows = 1000000000000000000LL;
  struct Element {
    long long rows = 0;
    long long min_row_bytes = 0;  // the fewest bytes one row can take
  };
  bool ascii = false;
  std::vector<Element> elements;
  HeaderLines lines(bytes);
  while (lines.Next()) {
    std::string keyword;
    const std::vector<std::string> values = WordsAfterKeyword(lines.text(), &keyword);
    const std::string where = path + ": PLY header line " + std::to_string(lines.number()) + ": ";
    if (keyword == "format") {
      ascii = !values.empty() && values[0] == "ascii";
    } else if (keyword == "element") {
      Element element;
      if (values.size() < 2 || !ParseWholeNumber(values[1], kMaxRows, &element.rows)) {
        return Status::Error(where + "expected \"element NAME COUNT\" with a whole COUNT >= 0");
      }
      elements.push_back(element);
    } else if (keyword == "property" && !elements.empty()) {
      long long row_bytes = 2;  // ASCII: one digit and a separator
      if (!ascii) {
        const auto scalar = values.empty() ? kScalarSize.end() : kScalarSize.find(values[0]);
        row_bytes = scalar != kScalarSize.end() ? scalar->second : 1;  // "list": its count, at least 1
      }
      elements.back().min_row_bytes += row_bytes;
    } else if (keyword == "end_header") {
      // A row without properties takes no bytes, so the bound below says
      // nothing about it, and PCL loops over every declared row (the
      // fuzzer's 4999999999999999 rows of such an element hung it).
      long double needed = 0;
      for (const Element& element : elements) {
        if (element.rows > 0 && element.min_row_bytes == 0) {
          return Status::Error(path + ": PLY header: an element declares rows but no property");
        }
        needed += static_cast<long double>(element.rows) * static_cast<long double>(element.min_row_bytes);
      }
      const long long data = static_cast<long long>(bytes.size()) - static_cast<long long>(lines.end_offset());
      if (needed > static_cast<long double>(data)) {
        char text[160];
        std::snprintf(text, sizeof(text),
                      ": truncated (the header declares %lld rows of its first element; the %lld bytes "
                      "after end_header cannot hold them)",
                      elements.front().rows, data);
        return Status::Error(path + text);
      }
      return Status::Ok();
    }
  }
  return Status::Error(path + ": not a PLY file (no end_header line)");
}

}  // namespace robocal::pointcloud_internal
