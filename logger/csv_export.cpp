#include "logger/csv_export.h"

#include <fstream>
#include <memory>
#include <stdexcept>
#include <unordered_map>

#include "logger/log_reader.h"
#include "logger/message_types.h"

namespace evoloco {

namespace fs = std::filesystem;

std::string csv_file_stem(const std::string& channel) {
  std::string s = channel;
  for (char& c : s) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-';
    if (!ok) c = '_';
  }
  return s;
}

std::string csv_escape(const std::string& field) {
  if (field.find_first_of(",\"\n\r") == std::string::npos) return field;
  std::string out = "\"";
  for (const char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

namespace {

// The columns of one CSV table. Messages of one channel may differ in array sizes, so the
// column list is the ordered union over all rows: a new name goes right after the last known
// name that preceded it in its row (q[12] lands after q[11], before qd[0]).
struct Table {
  std::vector<std::string> columns{"log_utime"};
  std::unordered_map<std::string, size_t> index{{"log_utime", 0}};
  std::unique_ptr<std::ofstream> out;
  fs::path path;
  int64_t rows = 0;

  void merge(const FlatRow& row) {
    size_t insert_at = 1;
    for (const auto& [name, _] : row) {
      const auto it = index.find(name);
      if (it != index.end()) {
        insert_at = it->second + 1;
        continue;
      }
      columns.insert(columns.begin() + static_cast<std::ptrdiff_t>(insert_at), name);
      for (size_t i = insert_at; i < columns.size(); ++i) index[columns[i]] = i;
      ++insert_at;
    }
  }

  void write(int64_t log_utime, const FlatRow& row, std::vector<const std::string*>& cells) {
    cells.assign(columns.size(), nullptr);
    const std::string t = std::to_string(log_utime);
    cells[0] = &t;
    for (const auto& [name, value] : row) cells[index.at(name)] = &value;
    std::string line;
    for (size_t i = 0; i < cells.size(); ++i) {
      if (i) line += ',';
      if (cells[i]) line += csv_escape(*cells[i]);
    }
    line += '\n';
    *out << line;
    ++rows;
  }
};

struct Tables {
  std::map<std::string, Table> main;            // by channel
  std::map<std::string, Table> sub;             // by channel, for types with nested rows
  std::map<std::string, std::string> sub_name;  // channel -> nested table name ("cells")
};

}  // namespace

ExportResult export_csv(const fs::path& log, const ExportOptions& options) {
  ExportResult result;
  Tables tables;
  FlatMessage flat;

  // Pass 1: which channels, which columns.
  {
    LogReader reader(log);
    while (auto ev = reader.next()) {
      if (!options.filter.accepts(ev->channel)) continue;
      const MessageType* type = find_message_type(ev->data);
      if (!type) {
        ++result.unknown_channels[ev->channel];
        continue;
      }
      if (!type->flatten(ev->data, flat)) {
        if (result.undecodable[ev->channel]++ == 0) {
          result.warnings.push_back(log.string() + ": byte offset " + std::to_string(ev->offset) +
                                    ": channel " + ev->channel + ": payload does not decode as " +
                                    type->name + " (skipped)");
        }
        continue;
      }
      tables.main[ev->channel].merge(flat.row);
      if (!flat.sub_table.empty()) {
        tables.sub_name[ev->channel] = flat.sub_table;
        Table& sub = tables.sub[ev->channel];  // exists even when no cell was seen
        for (const auto& r : flat.sub_rows) sub.merge(r);
      }
    }
    result.error = reader.error();
  }

  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) {
    throw std::runtime_error("cannot create export directory '" + options.out_dir.string() +
                             "': " + ec.message());
  }
  auto open = [&](Table& t, const std::string& stem) {
    t.path = options.out_dir / (stem + ".csv");
    t.out = std::make_unique<std::ofstream>(t.path, std::ios::binary | std::ios::trunc);
    if (!*t.out) throw std::runtime_error("cannot write '" + t.path.string() + "'");
    std::string header;
    for (size_t i = 0; i < t.columns.size(); ++i) {
      if (i) header += ',';
      header += csv_escape(t.columns[i]);
    }
    *t.out << header << '\n';
  };
  for (auto& [channel, t] : tables.main) open(t, csv_file_stem(channel));
  for (auto& [channel, t] : tables.sub) {
    open(t, csv_file_stem(channel) + "." + tables.sub_name.at(channel));
  }

  // Pass 2: the rows. Stops where pass 1 stopped (the reader stops at the same bad event).
  {
    LogReader reader(log);
    std::vector<const std::string*> cells;
    while (auto ev = reader.next()) {
      if (!options.filter.accepts(ev->channel)) continue;
      const MessageType* type = find_message_type(ev->data);
      if (!type || !type->flatten(ev->data, flat)) continue;
      tables.main.at(ev->channel).write(ev->timestamp_us, flat.row, cells);
      if (!flat.sub_table.empty()) {
        Table& sub = tables.sub.at(ev->channel);
        for (const auto& r : flat.sub_rows) sub.write(ev->timestamp_us, r, cells);
      }
    }
  }
  for (auto* group : {&tables.main, &tables.sub}) {
    for (auto& [_, t] : *group) {
      t.out->flush();
      if (!*t.out) throw std::runtime_error("write to '" + t.path.string() + "' failed");
      result.files[t.path] = t.rows;
    }
  }
  return result;
}

}  // namespace evoloco
