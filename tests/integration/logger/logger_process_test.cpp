// The logger and log tool processes over real udpm LCM (inside scripts/netns-run): a test
// publisher process sends states with seq jumps, commands and one message of every type.
#include <gtest/gtest.h>
#include <signal.h>
#include <evoloco/policy_select_t.hpp>
#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <thread>

#include "core/archive/archive_file.h"
#include "core/transport/lcm_bus.h"
#include "logger/log_reader.h"
#include "logger/log_summary.h"
#include "logger/run_info.h"
#include "tests/support/archive_fixture.h"
#include "tests/support/subprocess.h"
#include "tests/unit/logger/csv_file.h"
#include "tests/unit/logger/sample_messages.h"

namespace evoloco {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using testing::Subprocess;

// Subscribers in the test get a large UDP receive buffer, as the logger does, so a busy machine
// does not make them lose packets.
const std::string kSubscriberUrl = std::string(kDefaultLcmUrl) + "&recv_buf_size=4194304";

using testing::read_text;

std::vector<fs::path> logs_in(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".lcmlog") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Runs a program to completion; returns the exit status and puts its output in *output.
int run(std::vector<std::string> argv, const fs::path& out_file, std::string* output = nullptr) {
  Subprocess p(std::move(argv), out_file);
  const auto st = p.wait_for(30s);
  if (output) *output = read_text(out_file);
  return st ? *st : -1;
}

class LoggerProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(testing::udpm_available()) << "run inside scripts/netns-run";
  }

  // Starts evoloco-logger into dir and waits until it has subscribed.
  std::unique_ptr<Subprocess> start_logger(const fs::path& dir,
                                           std::vector<std::string> extra = {}) {
    std::vector<std::string> argv{testing::bin_path("evoloco-logger").string(), "--out",
                                  dir.string(), "--log.name", "run"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    logger_out_ = scratch_.path() / ("logger-" + std::to_string(++loggers_) + ".txt");
    auto p = std::make_unique<Subprocess>(argv, logger_out_);
    EXPECT_TRUE(testing::eventually(
        [&] { return read_text(logger_out_).find("recording") != std::string::npos; }, 10s))
        << read_text(logger_out_);
    return p;
  }

  // Runs the test publisher to its end.
  void publish(std::vector<std::string> args) {
    std::vector<std::string> argv{LOGGER_TEST_PUBLISHER};
    argv.insert(argv.end(), args.begin(), args.end());
    std::string out;
    ASSERT_EQ(run(argv, scratch_.path() / "publisher.txt", &out), 0) << out;
  }

  // A complete recording: 300 states at 1 kHz with 5 + 2 seq numbers skipped, 300 commands,
  // one sample of every type. Returns the log file; the logger's output is in logger_out_.
  // It is complete when wait_channel holds wait_count messages in the file.
  fs::path record(const fs::path& dir, std::vector<std::string> logger_args = {},
                  const std::string& wait_channel = "SAMPLE_TEST_RUN_INFO", int64_t wait_count = 1,
                  std::vector<std::string> publisher_args = {}) {
    auto logger = start_logger(dir, logger_args);
    std::vector<std::string> args{"--count", "300", "--rate_hz", "1000", "--skip", "100 5 200 2"};
    args.insert(args.end(), publisher_args.begin(), publisher_args.end());
    publish(args);
    // The last sample has reached the logger when its file holds it (flush every 100 ms).
    EXPECT_TRUE(testing::eventually(
        [&] {
          const auto files = logs_in(dir);
          if (files.empty()) return false;
          const auto s = summarize_log(files.back());
          return s.channels.channels().count(wait_channel) &&
                 s.channels.channels().at(wait_channel).messages >= wait_count;
        },
        10s));
    EXPECT_EQ(logger->stop(5s), 0) << read_text(logger_out_);
    const auto files = logs_in(dir);
    EXPECT_FALSE(files.empty());
    return files.empty() ? fs::path() : files.front();
  }

  testing::ScratchDir scratch_{"logger_process"};
  fs::path logger_out_;
  int loggers_ = 0;
};

TEST_F(LoggerProcess, RecordsAPublisherProcessAndPrintsStatisticsOnSigterm) {
  const fs::path simulator_ini = testing::source_path("config/simulator.ini");
  const fs::path log = record(scratch_.path() / "logs", {"--run.configs", simulator_ini.string()});
  const std::string out = read_text(logger_out_);
  EXPECT_NE(out.find("stopped (Terminated)"), std::string::npos) << out;
  // channel, type, messages, rate, bytes, seq gaps, resets, dropped, undecodable
  EXPECT_TRUE(std::regex_search(
      out, std::regex(R"(ROBOT_STATE +robot_state_t +300 +[0-9.]+ +[0-9]+ +7 +0 +0 +0\n)")))
      << out;
  EXPECT_TRUE(std::regex_search(out, std::regex(R"(ROBOT_COMMAND +joint_command_t +300 )"))) << out;

  const LogSummary s = summarize_log(log);
  EXPECT_FALSE(s.error);
  ASSERT_TRUE(s.run_info);
  EXPECT_EQ(s.run_info->process, "evoloco-logger");
  EXPECT_EQ(entry(*s.run_info, "robot"), "anymal");
  EXPECT_NE(entry(*s.run_info, "command_line").find("--out"), std::string::npos);
  EXPECT_NE(entry(*s.run_info, "config:evoloco-logger").find("flush_ms"), std::string::npos);
  EXPECT_EQ(entry(*s.run_info, "config:" + simulator_ini.string()), read_text(simulator_ini));
  // The run info is written again, naming the archive, when the sample archive passes.
  std::vector<run_info_t> infos;
  LogReader r(log);
  while (auto ev = r.next()) {
    if (ev->channel != kRunInfoChannel) continue;
    EXPECT_TRUE(infos.size() > 0 || ev->offset == 0);
    infos.emplace_back();
    infos.back().decode(ev->data.data(), 0, static_cast<int>(ev->data.size()));
  }
  // First the logger's own; then again when the sample archive passed (archive id), and when
  // the sample run_info_t of process "evoloco-test" passed (merged as evoloco-test/...).
  ASSERT_EQ(infos.size(), 3u);
  EXPECT_EQ(entry(infos[0], "archive_id"), "");
  const auto samples = testing::make_sample_messages(1);
  EXPECT_EQ(entry(infos[2], "archive_id"), samples.archive.archive_id);
  EXPECT_EQ(entry(infos[2], "evoloco-test/robot"), "anymal");
  EXPECT_EQ(entry(infos[2], "evoloco-test/version"), samples.run_info.version);
  const auto& st = s.channels.channels().at("ROBOT_STATE");
  EXPECT_EQ(st.messages, 300);
  EXPECT_EQ(st.seq_gaps, 7);
  EXPECT_EQ(s.channels.channels().at("ROBOT_COMMAND").seq_gaps, 7);  // commands echo state seq

  std::string stats;
  EXPECT_EQ(run({testing::bin_path("evoloco-log").string(), "stats", log.string()},
                scratch_.path() / "stats.txt", &stats),
            0)
      << stats;
  EXPECT_TRUE(std::regex_search(
      stats, std::regex(R"(ROBOT_STATE +robot_state_t +300 +[0-9.]+ +[0-9]+ +7 )")))
      << stats;
  EXPECT_NE(stats.find("robot anymal"), std::string::npos) << stats;
}

TEST_F(LoggerProcess, ExportDecodesEveryTypeFromARecordedRun) {
  // Also a 180-cell archive of ~120 KB: LCM fragments it, the logger's slot grows for it.
  const fs::path log = record(scratch_.path() / "logs", std::vector<std::string>{}, "BIG_ARCHIVE",
                              1, std::vector<std::string>{"--big_archive", "true"});
  const fs::path csv = scratch_.path() / "csv";
  std::string out;
  ASSERT_EQ(run({testing::bin_path("evoloco-log").string(), "export", log.string(), "--out",
                 csv.string()},
                scratch_.path() / "export.txt", &out),
            0)
      << out;
  const auto samples = testing::make_sample_messages(1);
  const std::map<std::string, std::string> types = {
      {"ROBOT_STATE", "robot_state_t"},       {"ROBOT_COMMAND", "joint_command_t"},
      {"SRBD_REFERENCE", "srbd_reference_t"}, {"CONTROLLER_STATUS", "controller_status_t"},
      {"EVOLOCO_ARCHIVE", "archive_t"},       {"EVOLOCO_PROGRESS", "evolver_progress_t"},
      {"POLICY_SELECT", "policy_select_t"},   {"SIM_CONTROL", "sim_control_t"},
      {"TEST_RUN_INFO", "run_info_t"},        {"EVOLOCO_RUN_INFO", "run_info_t"}};
  for (const auto& [base, type] : types) {
    const std::string channel = base == "EVOLOCO_RUN_INFO" ? base : "SAMPLE_" + base;
    const auto file = testing::read_csv(csv / (channel + ".csv"));
    ASSERT_FALSE(file.rows.empty()) << channel;
    for (const auto& field :
         testing::lcm_fields(testing::source_path("lcmtypes/" + type + ".lcm"))) {
      if (field == "cells") continue;  // in EVOLOCO_ARCHIVE.cells.csv
      bool found = false;
      for (const auto& h : file.header) {  // name, name[...] (array), name.x (nested struct)
        found = found || h == field || h.rfind(field + "[", 0) == 0 || h.rfind(field + ".", 0) == 0;
      }
      EXPECT_TRUE(found) << channel << " lacks " << field;
    }
  }
  const auto state = testing::read_csv(csv / "ROBOT_STATE.csv");
  ASSERT_EQ(state.rows.size(), 300u);
  EXPECT_EQ(state.at(299, "seq"), "306");
  const auto progress = testing::read_csv(csv / "SAMPLE_EVOLOCO_PROGRESS.csv");
  EXPECT_EQ(std::strtod(progress.at(0, "best_distance_m").c_str(), nullptr),
            samples.evolver_progress.best_distance_m);
  const auto cells = testing::read_csv(csv / "SAMPLE_EVOLOCO_ARCHIVE.cells.csv");
  ASSERT_EQ(cells.rows.size(), 3u);
  EXPECT_EQ(std::strtof(cells.at(1, "params[3]").c_str(), nullptr),
            samples.archive.cells[1].params[3]);
  const auto big = testing::read_csv(csv / "BIG_ARCHIVE.cells.csv");
  ASSERT_EQ(big.rows.size(), 180u);
  EXPECT_EQ(big.at(179, "params[149]"), "179149");
  EXPECT_EQ(testing::read_csv(csv / "BIG_ARCHIVE.csv").at(0, "archive_id"), "big");
  const auto status = testing::read_csv(csv / "SAMPLE_CONTROLLER_STATUS.csv");
  EXPECT_EQ(status.at(0, "fault_text"), samples.controller_status.fault_text);
}

TEST_F(LoggerProcess, LcmLogplayerPlaysTheFileBackAndASubscriberGetsEveryMessage) {
  const fs::path log = record(scratch_.path() / "logs");
  const LogSummary s = summarize_log(log);
  ASSERT_FALSE(s.error);

  lcm::LCM lcm(kSubscriberUrl);
  ASSERT_TRUE(lcm.good());
  struct Counter {
    std::map<std::string, int64_t> n;
    std::atomic<int64_t> total{0};
    void handle(const lcm::ReceiveBuffer*, const std::string& channel) {
      ++n[channel];
      ++total;
    }
  } counter;
  lcm::Subscription* sub = lcm.subscribe(".*", &Counter::handle, &counter);
  sub->setQueueCapacity(100000);
  std::atomic<bool> stop{false};
  std::thread receiver([&] {
    while (!stop) lcm.handleTimeout(20);
  });
  std::string out;
  const int status = run({LCM_LOGPLAYER, "-s", "1", "-l", kDefaultLcmUrl, log.string()},
                         scratch_.path() / "logplayer.txt", &out);
  EXPECT_TRUE(testing::eventually([&] { return counter.total.load() >= s.events; }, 5s));
  stop = true;
  receiver.join();
  EXPECT_EQ(status, 0) << out;
  EXPECT_EQ(counter.total.load(), s.events);
  for (const auto& [channel, st] : s.channels.channels()) {
    EXPECT_EQ(counter.n[channel], st.messages) << channel;
  }
}

TEST_F(LoggerProcess, ReplayToolPlaysTheLogOntoTheBusWithAChannelFilter) {
  const fs::path log = record(scratch_.path() / "logs");
  LcmBus bus({kSubscriberUrl, ""});
  std::vector<int64_t> seqs;
  int commands = 0;
  auto s1 = bus.subscribe<robot_state_t>(
      "ROBOT_STATE", [&](const robot_state_t& m, int64_t) { seqs.push_back(m.seq); });
  auto s2 = bus.subscribe<joint_command_t>("ROBOT_COMMAND",
                                           [&](const joint_command_t&, int64_t) { ++commands; });
  s1.set_queue_capacity(10000);
  std::atomic<bool> stop{false};
  std::thread receiver([&] {
    while (!stop) bus.handle_timeout_ms(20);
  });
  std::string out;
  EXPECT_EQ(run({testing::bin_path("evoloco-log").string(), "replay", log.string(), "--speed", "4",
                 "--channels", "ROBOT_STATE", "--lcm.url", kDefaultLcmUrl},
                scratch_.path() / "replay.txt", &out),
            0)
      << out;
  EXPECT_TRUE(testing::eventually([&] { return seqs.size() >= 300; }, 5s));
  stop = true;
  receiver.join();
  EXPECT_EQ(seqs.size(), 300u);
  EXPECT_EQ(commands, 0);
  EXPECT_NE(out.find("published 300 events"), std::string::npos) << out;
}

TEST_F(LoggerProcess, AfterKillNineTheFileIsReadableUpToTheLastFlush) {
  const fs::path dir = scratch_.path() / "logs";
  auto logger = start_logger(dir, {"--log.flush_ms", "20"});
  publish({"--count", "200", "--rate_hz", "2000", "--samples", "false"});
  // 200 states + 200 commands + the run info, all flushed while the logger still runs.
  ASSERT_TRUE(testing::eventually(
      [&] {
        const auto files = logs_in(dir);
        return !files.empty() && summarize_log(files.front()).events == 401;
      },
      10s));
  logger->signal(SIGKILL);
  ASSERT_EQ(logger->wait_for(5s), 128 + SIGKILL);
  const fs::path log = logs_in(dir).front();
  const LogSummary s = summarize_log(log);
  EXPECT_EQ(s.events, 401);
  EXPECT_FALSE(s.error) << *s.error;
  lcm::LogFile reference(log.string(), "r");
  int n = 0;
  while (reference.readNextEvent()) ++n;
  EXPECT_EQ(n, 401);
}

TEST_F(LoggerProcess, TruncatedAndCorruptLogsGiveClearErrorsAndExportTheValidPart) {
  const fs::path log = record(scratch_.path() / "logs");
  // Offsets of the events, to cut and corrupt at known places.
  std::vector<int64_t> offsets;
  std::vector<std::string> channels;
  {
    LogReader r(log);
    while (auto ev = r.next()) {
      offsets.push_back(ev->offset);
      channels.push_back(ev->channel);
    }
  }
  ASSERT_GT(offsets.size(), 400u);
  const fs::path cut = scratch_.path() / "cut.lcmlog";
  fs::copy_file(log, cut);
  fs::resize_file(cut, static_cast<uintmax_t>(offsets[300] + 30));  // inside event 300
  const int states_before =
      static_cast<int>(std::count(channels.begin(), channels.begin() + 300, "ROBOT_STATE"));

  std::string out;
  const fs::path csv = scratch_.path() / "csv";
  EXPECT_EQ(run({testing::bin_path("evoloco-log").string(), "export", cut.string(), "--out",
                 csv.string()},
                scratch_.path() / "export.txt", &out),
            1);
  EXPECT_NE(
      out.find(cut.string() + ": byte offset " + std::to_string(offsets[300]) + ": truncated"),
      std::string::npos)
      << out;
  EXPECT_EQ(testing::read_csv(csv / "ROBOT_STATE.csv").rows.size(),
            static_cast<size_t>(states_before));

  const fs::path bad = scratch_.path() / "bad.lcmlog";
  fs::copy_file(log, bad);
  {
    std::fstream f(bad, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(offsets[120]);
    f.put('\x55');
  }
  EXPECT_EQ(run({testing::bin_path("evoloco-log").string(), "stats", bad.string()},
                scratch_.path() / "stats.txt", &out),
            1);
  EXPECT_NE(
      out.find(bad.string() + ": byte offset " + std::to_string(offsets[120]) + ": bad sync word"),
      std::string::npos)
      << out;
  EXPECT_NE(out.find("120 events"), std::string::npos) << out;
}

TEST_F(LoggerProcess, RotationWritesNumberedFilesEachStartingWithTheRunInfo) {
  const fs::path dir = scratch_.path() / "logs";
  record(dir, {"--log.rotate_mb", "0.05"});
  const auto files = logs_in(dir);
  ASSERT_GE(files.size(), 4u);
  int64_t states = 0;
  for (size_t i = 0; i < files.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "run-%03zu.lcmlog", i);
    EXPECT_EQ(files[i].filename(), name);
    EXPECT_LE(fs::file_size(files[i]), 52429u);
    LogReader r(files[i]);
    auto first = r.next();
    ASSERT_TRUE(first);
    EXPECT_EQ(first->channel, kRunInfoChannel);
    const LogSummary s = summarize_log(files[i]);
    EXPECT_FALSE(s.error);
    if (s.channels.channels().count("ROBOT_STATE"))
      states += s.channels.channels().at("ROBOT_STATE").messages;
  }
  EXPECT_EQ(states, 300);
  // stats over the whole set counts across file boundaries: 300 states, 7 gaps.
  std::vector<std::string> argv{testing::bin_path("evoloco-log").string(), "stats"};
  for (const auto& f : files) argv.push_back(f.string());
  std::string out;
  EXPECT_EQ(run(argv, scratch_.path() / "stats.txt", &out), 0) << out;
  EXPECT_NE(out.find("log set of " + std::to_string(files.size()) + " files"), std::string::npos)
      << out;
  EXPECT_TRUE(std::regex_search(
      out, std::regex(R"(ROBOT_STATE +robot_state_t +300 +[0-9.]+ +[0-9]+ +7 +0 )")))
      << out;
}

TEST_F(LoggerProcess, ChannelFiltersOfTheLogger) {
  const fs::path log =
      record(scratch_.path() / "logs",
             {"--channels.include", "ROBOT_.*", "--channels.exclude", "ROBOT_COMMAND"},
             "ROBOT_STATE", 300);
  const LogSummary s = summarize_log(log);
  std::vector<std::string> names;
  for (const auto& [c, _] : s.channels.channels()) names.push_back(c);
  EXPECT_EQ(names, (std::vector<std::string>{"EVOLOCO_RUN_INFO", "ROBOT_STATE"}));
}

TEST_F(LoggerProcess, SigintStopsTheLoggerCleanlyToo) {
  auto logger = start_logger(scratch_.path() / "logs");
  logger->signal(SIGINT);
  EXPECT_EQ(logger->wait_for(5s), 0);
  EXPECT_NE(read_text(logger_out_).find("stopped (Interrupt)"), std::string::npos)
      << read_text(logger_out_);
  const LogSummary s = summarize_log(logs_in(scratch_.path() / "logs").front());
  EXPECT_FALSE(s.error);
  EXPECT_TRUE(s.run_info);
}

TEST_F(LoggerProcess, ProgramsHaveHelpAndNameBadInput) {
  std::string out;
  const auto logger = testing::bin_path("evoloco-logger").string();
  const auto tool = testing::bin_path("evoloco-log").string();
  EXPECT_EQ(run({logger, "--help"}, scratch_.path() / "h1.txt", &out), 0);
  EXPECT_NE(out.find("--channels.include"), std::string::npos);
  EXPECT_EQ(run({logger, "--log.flush_ms", "abc"}, scratch_.path() / "h2.txt", &out), 2);
  EXPECT_NE(out.find("log.flush_ms"), std::string::npos) << out;
  EXPECT_EQ(run({logger, "--channels.include", "ROBOT_("}, scratch_.path() / "h3.txt", &out), 2);
  EXPECT_NE(out.find("ROBOT_("), std::string::npos) << out;
  EXPECT_EQ(run({logger, "--out", "/proc/no/such/dir"}, scratch_.path() / "h3b.txt", &out), 2);
  EXPECT_NE(out.find("/proc/no/such/dir"), std::string::npos) << out;
  EXPECT_EQ(run({tool, "--help"}, scratch_.path() / "h4.txt", &out), 0);
  for (const char* cmd : {"stats", "export", "replay", "verify"}) {
    EXPECT_EQ(run({tool, cmd, "--help"}, scratch_.path() / "h5.txt", &out), 0) << cmd;
    EXPECT_NE(out.find(std::string("evoloco-log ") + cmd), std::string::npos) << out;
  }
  EXPECT_EQ(run({tool, "frobnicate"}, scratch_.path() / "h6.txt", &out), 2);
  EXPECT_EQ(run({tool, "stats", "/nonexistent.lcmlog"}, scratch_.path() / "h7.txt", &out), 2);
  EXPECT_NE(out.find("/nonexistent.lcmlog"), std::string::npos) << out;
}

TEST_F(LoggerProcess, VerifyToolReproducesTheCommandsOfARecordedRun) {
  const fs::path log = record(scratch_.path() / "logs");
  std::string out;
  // The publisher's commands come from pd_hold with the nominal stance, kp 80, kd 2.
  EXPECT_EQ(run({testing::bin_path("evoloco-log").string(), "verify", log.string()},
                scratch_.path() / "verify.txt", &out),
            0)
      << out;
  EXPECT_NE(out.find("300 compared, 300 equal"), std::string::npos) << out;
  EXPECT_EQ(run({testing::bin_path("evoloco-log").string(), "verify", log.string(), "--kp", "81"},
                scratch_.path() / "verify2.txt", &out),
            1);
  EXPECT_NE(out.find("first difference: command answering state seq 0"), std::string::npos) << out;
}

#ifdef EVOLOCO_SIMULATOR
// A lockstep run of the real simulator, answered by the pd_hold stand-in controller: the log
// holds one state and one command per physics step, and verify reproduces every command.
// (With the controller library, the stand-in becomes evoloco-controller and the producer the
// controller's.)
TEST_F(LoggerProcess, RecordsALockstepSimulatorRunThatVerifyReproduces) {
  const fs::path dir = scratch_.path() / "logs";
  auto logger = start_logger(dir);
  const fs::path responder_out = scratch_.path() / "responder.txt";
  Subprocess responder({LOGGER_TEST_PUBLISHER, "--respond_s", "30"}, responder_out);
  ASSERT_TRUE(testing::eventually(
      [&] { return read_text(responder_out).find("responding") != std::string::npos; }, 10s));
  std::string sim_out;
  ASSERT_EQ(run({EVOLOCO_SIMULATOR, "--sim.mode", "lockstep", "--sim.duration", "0.3"},
                scratch_.path() / "simulator.txt", &sim_out),
            0)
      << sim_out;
  ASSERT_TRUE(testing::eventually(
      [&] {
        const auto files = logs_in(dir);
        if (files.empty()) return false;
        const auto s = summarize_log(files.front());
        return s.channels.channels().count("ROBOT_COMMAND") &&
               s.channels.channels().at("ROBOT_COMMAND").messages >= 300;
      },
      10s));
  EXPECT_EQ(logger->stop(5s), 0);
  responder.stop();
  const fs::path log = logs_in(dir).front();
  const LogSummary s = summarize_log(log);
  const auto& states = s.channels.channels().at("ROBOT_STATE");
  EXPECT_GE(states.messages, 300);
  EXPECT_EQ(states.seq_gaps, 0);
  EXPECT_EQ(states.seq_resets, 0);  // lockstep never had to re-send a state
  std::string out;
  EXPECT_EQ(run({testing::bin_path("evoloco-log").string(), "verify", log.string()},
                scratch_.path() / "verify.txt", &out),
            0)
      << out;
  EXPECT_TRUE(
      std::regex_search(out, std::regex(R"(([0-9]+) compared, \1 equal, 0 missing, 0 unexpected)")))
      << out;
  EXPECT_EQ(run({testing::bin_path("evoloco-log").string(), "export", log.string(), "--out",
                 (scratch_.path() / "csv").string()},
                scratch_.path() / "export.txt", &out),
            0)
      << out;
  const auto csv = testing::read_csv(scratch_.path() / "csv" / "ROBOT_STATE.csv");
  EXPECT_EQ(csv.rows.size(), static_cast<size_t>(states.messages));
  EXPECT_EQ(csv.at(0, "joint_names[0]"), "LF_HAA");
}
#ifdef EVOLOCO_CONTROLLER
// The controller re-run on a recorded lockstep run of the real simulator and controller:
// stand-up, stand and a walk, every command reproduced exactly by `evoloco-log verify
// --producer controller`.
TEST_F(LoggerProcess, VerifyReproducesTheRealControllerOnALockstepRun) {
  const fs::path dir = scratch_.path() / "logs";
  const fs::path archive = scratch_.path() / "archive.lcmbin";
  save_archive(archive, testing::random_trot_archive());
  // The controller's configuration as one file, so the run and verify read the same one.
  std::string text = read_text(testing::source_path("config/controller.ini"));
  text = std::regex_replace(text, std::regex("file = robots/anymal.ini"),
                            "file = " + testing::source_path("config/robots/anymal.ini").string());
  text = std::regex_replace(text, std::regex("mode = real-time"), "mode = lockstep");
  text = std::regex_replace(text, std::regex("stand_up_s = 1.5"), "stand_up_s = 0.3");
  text = std::regex_replace(text, std::regex("auto_stand = false"), "auto_stand = true");
  const fs::path config = scratch_.path() / "controller.ini";
  std::ofstream(config) << text;
  auto logger = start_logger(dir);
  Subprocess controller(
      {EVOLOCO_CONTROLLER, "--config", config.string(), "--archive", archive.string()},
      scratch_.path() / "controller.txt");
  Subprocess simulator({EVOLOCO_SIMULATOR, "--sim.mode", "lockstep", "--sim.duration", "2.0"},
                       scratch_.path() / "simulator.txt");
  const fs::path ctrl_log = scratch_.path() / "controller.txt";
  ASSERT_TRUE(testing::eventually(
      [&] { return read_text(ctrl_log).find("mode stand\n") != std::string::npos; }, 30s))
      << read_text(ctrl_log);
  LcmBus bus({"udpm://239.255.76.67:7667?ttl=0", ""});
  policy_select_t walk{};
  walk.command = policy_select_t::COMMAND_WALK;
  walk.cell = 90;
  bus.publish("POLICY_SELECT", walk);
  ASSERT_EQ(simulator.wait_for(60s).value_or(-1), 0)
      << read_text(scratch_.path() / "simulator.txt");
  controller.stop();
  ASSERT_TRUE(testing::eventually(
      [&] {
        const auto files = logs_in(dir);
        return !files.empty() &&
               summarize_log(files.front()).channels.channels().count("ROBOT_COMMAND") &&
               summarize_log(files.front()).channels.channels().at("ROBOT_COMMAND").messages >=
                   1900;
      },
      10s));
  EXPECT_EQ(logger->stop(5s), 0);
  const fs::path log = logs_in(dir).front();
  const std::string ctrl_out = read_text(scratch_.path() / "controller.txt");
  EXPECT_NE(ctrl_out.find("mode walk"), std::string::npos) << ctrl_out;
  std::string out;
  EXPECT_EQ(
      run({testing::bin_path("evoloco-log").string(), "verify", log.string(), "--producer",
           "controller", "--controller_config", config.string(), "--archive", archive.string()},
          scratch_.path() / "verify.txt", &out),
      0)
      << out << ctrl_out;
  EXPECT_TRUE(
      std::regex_search(out, std::regex(R"(([0-9]+) compared, \1 equal, 0 missing, 0 unexpected)")))
      << out;
}
#endif
#endif

}  // namespace
}  // namespace evoloco
