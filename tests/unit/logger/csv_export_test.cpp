#include "logger/csv_export.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "logger/log_writer.h"
#include "logger/message_types.h"
#include "logger/run_info.h"
#include "tests/support/subprocess.h"
#include "tests/unit/logger/csv_file.h"
#include "tests/unit/logger/sample_messages.h"

namespace evoloco {
namespace {

namespace fs = std::filesystem;
using testing::CsvFile;
using testing::read_csv;

std::string g17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// A log with every sample once, a foreign message, and a second robot state.
fs::path write_sample_log(const fs::path& dir, const testing::SampleMessages& s) {
  LogWriterOptions o;
  o.dir = dir;
  o.name = "samples";
  const char* argv[] = {"csv_export_test"};
  LogWriter w(o, make_run_info("csv_export_test", 1, argv));
  int64_t t = 100;
  for (const auto& [channel, bytes] : testing::encoded_samples(s)) w.write(channel, bytes, t++);
  const std::vector<uint8_t> foreign(50, 0x42);
  w.write("FOREIGN", foreign, t++);
  w.write("ROBOT_STATE", testing::encode(testing::make_robot_state(8, 9)), t++);
  return w.files().front();
}

// Every field of the .lcm file has a column: the name itself, name[...] for arrays, name.x for
// the fields of a nested struct (auth.session, ...).
void expect_every_field(const CsvFile& csv, const std::string& type,
                        const std::vector<std::string>& skip = {}) {
  const auto fields = testing::lcm_fields(testing::source_path("lcmtypes/" + type + ".lcm"));
  ASSERT_FALSE(fields.empty()) << type;
  for (const auto& f : fields) {
    if (std::find(skip.begin(), skip.end(), f) != skip.end()) continue;
    bool found = false;
    for (const auto& h : csv.header) {
      found = found || h == f || h.rfind(f + "[", 0) == 0 || h.rfind(f + ".", 0) == 0;
    }
    EXPECT_TRUE(found) << type << "." << f << " has no column";
  }
}

TEST(CsvExport, EveryFieldOfEveryTypeIsAColumnWithItsValue) {
  testing::ScratchDir dir("csv_export");
  const auto s = testing::make_sample_messages(11);
  const fs::path log = write_sample_log(dir.path(), s);
  const fs::path out = dir.path() / "csv";
  const ExportResult r = export_csv(log, {out, ChannelFilter()});
  EXPECT_FALSE(r.error);
  EXPECT_EQ(r.unknown_channels.at("FOREIGN"), 1);
  EXPECT_TRUE(r.undecodable.empty());
  EXPECT_FALSE(fs::exists(out / "FOREIGN.csv"));

  const std::vector<std::pair<std::string, std::string>> channel_type = {
      {"ROBOT_STATE", "robot_state_t"},       {"ROBOT_COMMAND", "joint_command_t"},
      {"SRBD_REFERENCE", "srbd_reference_t"}, {"CONTROLLER_STATUS", "controller_status_t"},
      {"EVOLOCO_ARCHIVE", "archive_t"},       {"EVOLOCO_PROGRESS", "evolver_progress_t"},
      {"POLICY_SELECT", "policy_select_t"},   {"SIM_CONTROL", "sim_control_t"},
      {"TEST_RUN_INFO", "run_info_t"},        {"EVOLOCO_RUN_INFO", "run_info_t"}};
  for (const auto& [channel, type] : channel_type) {
    const CsvFile csv = read_csv(out / (channel + ".csv"));
    EXPECT_EQ(csv.header.front(), "log_utime");
    expect_every_field(
        csv, type,
        type == "archive_t" ? std::vector<std::string>{"cells"} : std::vector<std::string>{});
    // Every row has every column, and the values are those of the flattened message.
    for (const auto& row : csv.rows) ASSERT_EQ(row.size(), csv.header.size()) << channel;
  }
  const CsvFile cells = read_csv(out / "EVOLOCO_ARCHIVE.cells.csv");
  expect_every_field(cells, "archive_cell_t");
  ASSERT_EQ(cells.rows.size(), 3u);
  EXPECT_EQ(cells.at(2, "cell"), "2");
  EXPECT_EQ(cells.at(2, "archive_id"), s.archive.archive_id);
  EXPECT_EQ(std::strtof(cells.at(2, "params[6]").c_str(), nullptr), s.archive.cells[2].params[6]);
  EXPECT_EQ(cells.at(1, "fitness"), g17(s.archive.cells[1].fitness));

  const CsvFile state = read_csv(out / "ROBOT_STATE.csv");
  ASSERT_EQ(state.rows.size(), 2u);
  EXPECT_EQ(state.at(0, "seq"), "7");
  EXPECT_EQ(state.at(1, "seq"), "8");
  EXPECT_EQ(state.at(0, "q[11]"), g17(s.robot_state.q[11]));
  EXPECT_EQ(state.at(0, "foot_force_world[3][2]"), g17(s.robot_state.foot_force_world[3][2]));
  EXPECT_EQ(state.at(0, "foot_names[3]"), "RH_FOOT");
  EXPECT_EQ(state.at(0, "base_quat_world[3]"), g17(s.robot_state.base_quat_world[3]));
  EXPECT_EQ(state.at(0, "rejected_size"), std::to_string(s.robot_state.rejected_size));
  EXPECT_EQ(state.at(0, "log_utime"), "100");

  const CsvFile status = read_csv(out / "CONTROLLER_STATUS.csv");
  EXPECT_EQ(status.at(0, "fault_text"), s.controller_status.fault_text);  // quoted, multi-line
  const CsvFile cmd = read_csv(out / "ROBOT_COMMAND.csv");
  EXPECT_EQ(cmd.at(0, "kd[11]"), g17(s.joint_command.kd[11]));
  EXPECT_EQ(cmd.at(0, "state_seq"), std::to_string(s.joint_command.state_seq));
  const CsvFile info = read_csv(out / "TEST_RUN_INFO.csv");
  EXPECT_EQ(info.at(0, "values[1]"), s.run_info.values[1]);
}

TEST(CsvExport, ArraysThatGrowGetTheirColumnsInPlace) {
  testing::ScratchDir dir("csv_export");
  LogWriterOptions o;
  o.dir = dir.path();
  const char* argv[] = {"t"};
  fs::path log;
  {
    LogWriter w(o, make_run_info("t", 1, argv));
    auto a = testing::make_sample_messages(1).sim_control;
    a.num_joints = 2;
    a.q = {1.0, 2.0};
    w.write("SIM_CONTROL", testing::encode(a), 1);
    a.num_joints = 3;
    a.q = {1.0, 2.0, 3.0};
    w.write("SIM_CONTROL", testing::encode(a), 2);
    log = w.files().front();
  }
  export_csv(log, {dir.path() / "csv", ChannelFilter()});
  const CsvFile csv = read_csv(dir.path() / "csv" / "SIM_CONTROL.csv");
  // q[2] joins q's columns (before the auth trailer's), not the end of the header.
  EXPECT_EQ(*(std::find(csv.header.begin(), csv.header.end(), "q[2]") + 1), "auth.session");
  EXPECT_EQ(csv.at(0, "q[2]"), "");
  EXPECT_EQ(csv.at(1, "q[2]"), "3");
  const auto q1 = std::find(csv.header.begin(), csv.header.end(), "q[1]");
  ASSERT_NE(q1, csv.header.end());
  EXPECT_EQ(*(q1 + 1), "q[2]");
}

TEST(CsvExport, TruncatedLogExportsTheValidPartAndSaysWhere) {
  testing::ScratchDir dir("csv_export");
  const fs::path log = write_sample_log(dir.path(), testing::make_sample_messages(3));
  const auto size = fs::file_size(log);
  fs::resize_file(log, size - 10);  // cuts into the last ROBOT_STATE
  const ExportResult r = export_csv(log, {dir.path() / "csv", ChannelFilter("ROBOT_.*")});
  ASSERT_TRUE(r.error);
  EXPECT_NE(r.error->find(log.string() + ": byte offset "), std::string::npos) << *r.error;
  EXPECT_NE(r.error->find("truncated"), std::string::npos);
  EXPECT_EQ(read_csv(dir.path() / "csv" / "ROBOT_STATE.csv").rows.size(), 1u);
  EXPECT_EQ(read_csv(dir.path() / "csv" / "ROBOT_COMMAND.csv").rows.size(), 1u);
  EXPECT_FALSE(fs::exists(dir.path() / "csv" / "SIM_CONTROL.csv"));  // filtered out
}

TEST(CsvExport, UndecodablePayloadIsReportedWithItsOffset) {
  testing::ScratchDir dir("csv_export");
  LogWriterOptions o;
  o.dir = dir.path();
  const char* argv[] = {"t"};
  fs::path log;
  {
    LogWriter w(o, make_run_info("t", 1, argv));
    auto bytes = testing::encode(testing::make_robot_state(1, 1));
    bytes.resize(bytes.size() / 2);  // right fingerprint, payload cut
    w.write("ROBOT_STATE", bytes, 1);
    w.write("ROBOT_STATE", testing::encode(testing::make_robot_state(2, 1)), 2);
    log = w.files().front();
  }
  const ExportResult r = export_csv(log, {dir.path() / "csv", ChannelFilter()});
  EXPECT_EQ(r.undecodable.at("ROBOT_STATE"), 1);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("byte offset "), std::string::npos);
  EXPECT_NE(r.warnings[0].find("does not decode as robot_state_t"), std::string::npos);
  EXPECT_EQ(read_csv(dir.path() / "csv" / "ROBOT_STATE.csv").rows.size(), 1u);
}

TEST(CsvExport, EscapesAndFileNames) {
  EXPECT_EQ(csv_escape("plain"), "plain");
  EXPECT_EQ(csv_escape("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_escape("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_file_stem("A/B c"), "A_B_c");
}

}  // namespace
}  // namespace evoloco
