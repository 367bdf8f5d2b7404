// The logger's per-field flatteners (logger/message_types.cpp) against the .lcm schemas: the
// test parses lcmtypes/*.lcm and checks that every type of the package has a flattener and that
// each flattened row holds exactly the schema's fields, in order, with arrays expanded to the
// sizes the message's own length fields give. A field added to a .lcm file and not to its
// flattener (or the reverse) fails here, by name.
//
// The flatteners' two rules beyond "one column per value" are written down here too: a byte
// array is one hex column (auth.mac), and archive_t's cells go to a sub-table whose rows start
// with the archive's utime, seq, archive_id and the cell index.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "logger/message_types.h"
#include "tests/support/subprocess.h"
#include "tests/unit/logger/sample_messages.h"

namespace evoloco {
namespace {

struct SchemaField {
  std::string type, name;
  std::vector<std::string> dims;  // numbers or names of length fields
};
using Schemas = std::map<std::string, std::vector<SchemaField>>;  // struct name -> fields

std::string without_comments(const std::string& text) {
  return std::regex_replace(std::regex_replace(text, std::regex("//[^\n]*"), ""),
                            std::regex("/\\*[\\s\\S]*?\\*/"), "");
}

Schemas parse_schemas() {
  Schemas schemas;
  const auto dir = testing::source_path("lcmtypes");
  const std::regex struct_re("struct\\s+(\\w+)\\s*\\{([^}]*)\\}");
  const std::regex field_re("^\\s*([\\w.]+)\\s+(\\w+)\\s*((?:\\[\\s*\\w+\\s*\\]\\s*)*)$");
  const std::regex dim_re("\\[\\s*(\\w+)\\s*\\]");
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".lcm") continue;
    const std::string text = without_comments(testing::read_text(entry.path()));
    for (std::sregex_iterator s(text.begin(), text.end(), struct_re), end; s != end; ++s) {
      std::vector<SchemaField>& fields = schemas[(*s)[1]];
      std::istringstream body((*s)[2].str());
      for (std::string statement; std::getline(body, statement, ';');) {
        if (statement.find_first_not_of(" \t\n\r") == std::string::npos) continue;
        if (std::regex_search(statement, std::regex("^\\s*const\\s"))) continue;
        std::smatch m;
        if (!std::regex_match(statement, m, field_re)) {
          ADD_FAILURE() << entry.path() << ": cannot read field '" << statement << "'";
          continue;
        }
        SchemaField f{m[1], m[2], {}};
        const std::string dims = m[3];
        for (std::sregex_iterator d(dims.begin(), dims.end(), dim_re); d != end; ++d)
          f.dims.push_back((*d)[1]);
        fields.push_back(f);
      }
    }
  }
  return schemas;
}

// The columns the schema says a row holds; variable sizes are read from the row itself (the
// length field comes before the arrays it sizes).
class ExpectedColumns {
 public:
  ExpectedColumns(const Schemas& schemas, const FlatRow& row) : schemas_(schemas) {
    for (const auto& [k, v] : row) values_[k] = v;
  }

  std::vector<std::string> of(const std::string& type, const std::string& prefix = "") {
    std::vector<std::string> out;
    for (const SchemaField& f : schemas_.at(type)) {
      if (type == "archive_t" && f.name == "cells") continue;  // the sub-table
      add(f, prefix, prefix + f.name, 0, out);
    }
    return out;
  }

 private:
  void add(const SchemaField& f, const std::string& prefix, const std::string& name, size_t dim,
           std::vector<std::string>& out) {
    if (f.type == "byte" && !f.dims.empty()) {  // one hex column
      out.push_back(name);
      return;
    }
    if (dim == f.dims.size()) {
      if (schemas_.count(f.type)) {
        const auto nested = of(f.type, name + ".");
        out.insert(out.end(), nested.begin(), nested.end());
      } else {
        out.push_back(name);
      }
      return;
    }
    const std::string& d = f.dims[dim];
    const int n = std::isdigit(static_cast<unsigned char>(d[0]))
                      ? std::stoi(d)
                      : std::stoi(values_.at(prefix + d));
    for (int i = 0; i < n; ++i) add(f, prefix, name + "[" + std::to_string(i) + "]", dim + 1, out);
  }

  const Schemas& schemas_;
  std::map<std::string, std::string> values_;
};

std::vector<std::string> names(const FlatRow& row) {
  std::vector<std::string> out;
  for (const auto& [k, v] : row) out.push_back(k);
  return out;
}

TEST(MessageSchema, TheSchemasParse) {
  const Schemas schemas = parse_schemas();
  ASSERT_TRUE(schemas.count("robot_state_t"));
  const auto& f = schemas.at("robot_state_t");
  ASSERT_GE(f.size(), 3u);
  EXPECT_EQ(f[0].name, "utime");
  EXPECT_EQ(f[0].type, "int64_t");
  const auto force =
      std::find_if(f.begin(), f.end(), [](const auto& x) { return x.name == "foot_force_world"; });
  ASSERT_NE(force, f.end());
  EXPECT_EQ(force->dims, (std::vector<std::string>{"num_feet", "3"}));
}

TEST(MessageSchema, EveryTypeOfThePackageHasAFlattener) {
  const Schemas schemas = parse_schemas();
  for (const auto& [name, fields] : schemas) {
    if (name == "auth_t") continue;  // only ever nested (the authentication trailer)
    const auto& types = message_types();
    EXPECT_TRUE(std::any_of(types.begin(), types.end(),
                            [&](const MessageType& t) { return name == t.name; }))
        << name << " has no entry in logger/message_types.cpp";
  }
  for (const MessageType& t : message_types()) {
    EXPECT_TRUE(schemas.count(t.name)) << t.name << " is not in lcmtypes/*.lcm";
  }
}

TEST(MessageSchema, EveryFlattenedRowHoldsExactlyTheSchemasFields) {
  const Schemas schemas = parse_schemas();
  const testing::SampleMessages samples = testing::make_sample_messages(11);
  auto payloads = testing::encoded_samples(samples);
  payloads.emplace_back("cell", testing::encode(samples.archive.cells.at(0)));
  int checked = 0;
  for (const auto& [channel, bytes] : payloads) {
    const MessageType* type = find_message_type(bytes);
    ASSERT_NE(type, nullptr) << channel;
    FlatMessage flat;
    ASSERT_TRUE(type->flatten(bytes, flat)) << channel;
    EXPECT_EQ(names(flat.row), ExpectedColumns(schemas, flat.row).of(type->name))
        << type->name << ": the flattener and lcmtypes/" << type->name << ".lcm differ";
    if (std::string(type->name) == "archive_t") {
      ASSERT_EQ(flat.sub_table, "cells");
      ASSERT_EQ(flat.sub_rows.size(), samples.archive.cells.size());
      for (const FlatRow& cell : flat.sub_rows) {
        std::vector<std::string> expected{"utime", "seq", "archive_id", "cell"};
        const auto fields = ExpectedColumns(schemas, cell).of("archive_cell_t");
        expected.insert(expected.end(), fields.begin(), fields.end());
        EXPECT_EQ(names(cell), expected) << "archive_t cells table";
      }
    } else {
      EXPECT_TRUE(flat.sub_rows.empty()) << type->name;
    }
    ++checked;
  }
  // Every flattener ran on a sample (a new type needs a sample in sample_messages.cpp too).
  EXPECT_EQ(checked, static_cast<int>(message_types().size()));
}

}  // namespace
}  // namespace evoloco
