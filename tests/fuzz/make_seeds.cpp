// evoloco-fuzz-seeds: writes the message seeds of the fuzz corpora (tests/fuzz/make-seeds runs
// it): one encoded message of every project type, from the logger tests' sample messages (every
// field set), and a short log of them written by the project's LogWriter.
//   evoloco-fuzz-seeds OUT_DIR   ->  OUT_DIR/lcm_messages/<type>.bin, OUT_DIR/log_reader/
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/config/config.h"
#include "logger/log_writer.h"
#include "logger/run_info.h"
#include "tests/unit/logger/sample_messages.h"

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-fuzz-seeds", [&] {
    if (argc != 2 || std::string(argv[1]) == "--help") {
      std::printf(
          "usage: evoloco-fuzz-seeds OUT_DIR\n"
          "Writes OUT_DIR/lcm_messages/<type>.bin (one message of every type) and\n"
          "OUT_DIR/log_reader/samples-000.lcmlog (those messages as a log).\n");
      return argc == 2 ? 0 : 2;
    }
    namespace fs = std::filesystem;
    const fs::path out = argv[1];
    fs::create_directories(out / "lcm_messages");
    const auto samples = evoloco::testing::make_sample_messages(7);
    const char* types[] = {"robot_state_t",       "joint_command_t", "srbd_reference_t",
                           "controller_status_t", "archive_t",       "evolver_progress_t",
                           "policy_select_t",     "sim_control_t",   "run_info_t"};
    const auto encoded = evoloco::testing::encoded_samples(samples);
    for (size_t i = 0; i < encoded.size(); ++i) {
      std::ofstream f(out / "lcm_messages" / (std::string(types[i]) + ".bin"), std::ios::binary);
      f.write(reinterpret_cast<const char*>(encoded[i].second.data()),
              static_cast<std::streamsize>(encoded[i].second.size()));
    }
    evoloco::LogWriterOptions o;
    o.dir = out / "log_reader";
    o.name = "samples";
    const char* run_argv[] = {"evoloco-fuzz-seeds"};
    evoloco::LogWriter log(o, evoloco::make_run_info("evoloco-fuzz-seeds", 1, run_argv));
    int64_t utime = 1000;
    for (const auto& [channel, bytes] : encoded) log.write(channel, bytes, utime += 1000);
    log.flush();
    std::printf("wrote %zu messages and %s\n", encoded.size(), log.files().front().c_str());
    return 0;
  });
}
