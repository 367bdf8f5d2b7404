#pragma once
// Test helpers: read a CSV file (RFC 4180 quoting) and list the fields of an .lcm type.
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace evoloco::testing {

struct CsvFile {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  // The value of column name in row i ("" when absent); throws for an unknown column.
  const std::string& at(size_t row, const std::string& column) const {
    for (size_t c = 0; c < header.size(); ++c) {
      if (header[c] == column) return rows.at(row).at(c);
    }
    throw std::out_of_range("no column '" + column + "'");
  }
  bool has(const std::string& column) const {
    for (const auto& h : header) {
      if (h == column) return true;
    }
    return false;
  }
};

inline CsvFile read_csv(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::vector<std::vector<std::string>> lines(1);
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      lines.back().push_back(field);
      field.clear();
    } else if (c == '\n') {
      lines.back().push_back(field);
      field.clear();
      lines.emplace_back();
    } else {
      field += c;
    }
  }
  if (lines.back().empty()) lines.pop_back();
  CsvFile f;
  if (lines.empty()) return f;
  f.header = lines.front();
  f.rows.assign(lines.begin() + 1, lines.end());
  return f;
}

// The non-const field names of an .lcm struct, in order.
inline std::vector<std::string> lcm_fields(const std::filesystem::path& lcm_file) {
  std::ifstream in(lcm_file);
  std::vector<std::string> names;
  const std::regex field(
      R"(^\s*([A-Za-z_][A-Za-z0-9_.]*)\s+([A-Za-z_][A-Za-z0-9_]*)\s*(\[.*\])?\s*;)");
  for (std::string line; std::getline(in, line);) {
    line = line.substr(0, line.find("//"));
    std::smatch m;
    if (std::regex_search(line, m, field) && m[1] != "const" && m[1] != "package") {
      names.push_back(m[2]);
    }
  }
  return names;
}

}  // namespace evoloco::testing
