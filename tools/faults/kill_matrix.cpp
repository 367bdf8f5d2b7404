#include "tools/faults/kill_matrix.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>

#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include <evoloco/policy_select_t.hpp>

#include "core/process/child_process.h"
#include "core/timing/rate_loop.h"
#include "core/transport/lcm_bus.h"
#include "logger/log_reader.h"
#include "tools/timing/stack_probe.h"

namespace evoloco {

namespace {

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::ostringstream o;
  o << in.rdbuf();
  return o.str();
}

// The pid of the newest "evoloco-launch: started NAME (pid N)" line, -1 when none.
pid_t newest_pid(const std::filesystem::path& launcher_log, const std::string& name) {
  const std::string text = read_text(launcher_log);
  const std::string key = "evoloco-launch: started " + name + " (pid ";
  const size_t at = text.rfind(key);
  if (at == std::string::npos) return -1;
  return static_cast<pid_t>(std::atol(text.c_str() + at + key.size()));
}

void send_select(LcmBus& bus, int8_t command, double heading_deg) {
  policy_select_t m{};
  m.command = command;
  m.by_heading = true;
  m.heading_rad = heading_deg * M_PI / 180.0;
  for (int i = 0; i < 3; ++i) {  // udpm may drop one
    m.seq = i;
    m.utime = wall_utime();
    bus.publish("POLICY_SELECT", m);
  }
}

std::string describe(int wstatus) {
  if (WIFEXITED(wstatus)) return "exit " + std::to_string(WEXITSTATUS(wstatus));
  if (WIFSIGNALED(wstatus)) return "signal " + std::to_string(WTERMSIG(wstatus));
  return "?";
}

std::string fmt_ms(double ms) {
  if (ms < 0) return "not seen";
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(1);
  o << ms;
  return o.str();
}

}  // namespace

KillRun run_kill_matrix(const KillOptions& o) {
  KillRun run;
  std::filesystem::create_directories(o.work_dir / "logs");
  const auto launch_ini = o.work_dir / "kill-matrix-launch.ini";
  const auto launcher_log = o.work_dir / "launcher.log";
  run.launcher_log = launcher_log.string();
  const std::string bus_args =
      " --lcm.url " + o.url +
      (o.channel_suffix.empty() ? std::string() : " --lcm.channel_suffix " + o.channel_suffix);
  const std::string rt =
      o.fifo_priority > 0 ? " --realtime.fifo_priority " + std::to_string(o.fifo_priority) : "";
  {
    std::ofstream ini(launch_ini);
    ini << "# written by the kill matrix (tools/faults/kill_matrix.cpp)\n"
        << "[launch]\ngrace = 2\nduration = 0\n"
        << "[simulator]\nrun = true\nargs = --config "
        << (o.source_dir / "config/simulator.ini").string() << bus_args << " --sim.report_period 0"
        << rt << "\non_exit = restart\nmax_restarts = 3\n"
        << "[controller]\nrun = true\nargs = --config "
        << (o.source_dir / "config/controller.ini").string() << bus_args << " --archive "
        << o.archive << rt << "\non_exit = restart\nmax_restarts = 3\nstart_delay = 0.3\n"
        << "[logger]\nrun = true\nargs = --config " << (o.source_dir / "config/logger.ini").string()
        << bus_args << " --out " << (o.work_dir / "logs").string()
        << "\non_exit = restart\nmax_restarts = 3\n"
        << "[evolver]\nrun = false\n[spy]\nrun = false\n";
  }
  // Orphans (the launcher's children once it is killed) are re-parented to this process, so
  // their exits can be waited for and nothing is left as a zombie.
  prctl(PR_SET_CHILD_SUBREAPER, 1);
  LcmBus bus({o.url, o.channel_suffix});
  StackProbe probe(bus, 1000);
  auto launcher = std::make_unique<ChildProcess>(
      std::vector<std::string>{(o.bin_dir / "evoloco-launch").string(), "--config",
                               launch_ini.string()},
      logged_child(launcher_log));
  const int64_t step_ns = static_cast<int64_t>(o.step_timeout_s * 1e9);
  const auto spin_until = [&](auto&& pred, int64_t timeout_ns) {
    const int64_t end = monotonic_ns() + timeout_ns;
    while (monotonic_ns() < end) {
      probe.spin(1);
      if (pred()) return true;
    }
    return pred();
  };
  const auto spin_for = [&](double s) {
    spin_until([] { return false; }, static_cast<int64_t>(s * 1e9));
  };
  // Stand up and walk heading 0 (asking again every 2 s, whatever happens meanwhile: a fault
  // during the stand-up, a request lost to a controller still starting), then walk for walk_s.
  const auto stand_and_walk = [&] {
    const int64_t end = monotonic_ns() + step_ns;
    int64_t last_ask = 0;
    while (monotonic_ns() < end) {
      probe.spin(2);
      const int8_t mode = probe.mode();
      if (mode == controller_status_t::MODE_WALK) {
        spin_for(o.walk_s);
        if (probe.mode() == controller_status_t::MODE_WALK) return true;
        continue;
      }
      if (monotonic_ns() - last_ask < 2'000'000'000) continue;
      if (mode == controller_status_t::MODE_STAND) {
        send_select(bus, policy_select_t::COMMAND_WALK, 0);
        last_ask = monotonic_ns();
      } else if (mode != controller_status_t::MODE_STAND_UP) {
        send_select(bus, policy_select_t::COMMAND_STAND, 0);
        last_ask = monotonic_ns();
      }
    }
    return false;
  };

  // Start-up: a state and a status, then stand and walk.
  if (!spin_until([&] { return probe.have_state() && probe.mode() >= 0; }, 2 * step_ns)) {
    run.error = "no ROBOT_STATE and CONTROLLER_STATUS within " +
                std::to_string(2 * o.step_timeout_s) + " s (" + launcher_log.string() + ")";
    return run;
  }
  if (!stand_and_walk()) {
    run.error = "the robot did not stand and walk at start-up (" + launcher_log.string() + ")";
    return run;
  }

  for (const std::string& target : o.targets) {
    KillResult r;
    r.target = target;
    if (target == "launcher") {
      std::map<std::string, pid_t> kids;
      for (const char* n : {"simulator", "controller", "logger"})
        kids[n] = newest_pid(launcher_log, n);
      const int64_t t0 = monotonic_ns();
      r.killed = kill(launcher->pid(), SIGKILL) == 0;
      launcher->wait_for(std::chrono::seconds(5));  // reap the launcher itself
      std::map<std::string, int> status;
      const int64_t end = t0 + step_ns;
      while (status.size() < kids.size() && monotonic_ns() < end) {
        for (const auto& [name, pid] : kids) {
          if (status.count(name) || pid <= 0) continue;
          int st = 0;
          if (waitpid(pid, &st, WNOHANG) == pid) status[name] = st;
        }
        probe.spin(1);
      }
      r.children_exited = status.size() == kids.size();
      if (r.children_exited) r.children_exit_ms = (monotonic_ns() - t0) * 1e-6;
      for (const auto& [name, pid] : kids) {
        r.children_status += (r.children_status.empty() ? "" : ", ") + name + " " +
                             (status.count(name) ? describe(status[name]) : "STILL RUNNING");
        if (!status.count(name) && pid > 0) {
          kill(pid, SIGKILL);
          waitpid(pid, nullptr, 0);
        }
      }
      run.results.push_back(r);
      continue;
    }
    const pid_t pid = newest_pid(launcher_log, target);
    if (pid <= 0) {
      r.error = "no pid of " + target + " in " + launcher_log.string();
      run.results.push_back(r);
      continue;
    }
    std::vector<std::filesystem::path> logs_before;
    for (const auto& e : std::filesystem::directory_iterator(o.work_dir / "logs"))
      logs_before.push_back(e.path());
    const int64_t t0 = monotonic_ns();
    probe.arm_detection(t0);
    r.killed = kill(pid, SIGKILL) == 0;
    if (target == "simulator") {
      spin_until([&] { return probe.stale_seen_ns() >= 0; }, step_ns);
      if (probe.stale_seen_ns() >= 0) r.detect_ms = (probe.stale_seen_ns() - t0) * 1e-6;
      r.detected_by = "controller: stale state (CONTROLLER_STATUS)";
    } else if (target == "controller") {
      spin_until([&] { return probe.watchdog_seen_ns() >= 0; }, step_ns);
      if (probe.watchdog_seen_ns() >= 0) r.detect_ms = (probe.watchdog_seen_ns() - t0) * 1e-6;
      r.detected_by = "robot: watchdog, damping (ROBOT_STATE)";
    }
    // The launcher restarts it (on_exit = restart, after 0.5 s).
    r.restarted = spin_until(
        [&] {
          const pid_t now_pid = newest_pid(launcher_log, target);
          return now_pid > 0 && now_pid != pid;
        },
        step_ns);
    if (r.restarted) r.restart_ms = (monotonic_ns() - t0) * 1e-6;
    if (target == "logger") {
      // Nobody else may notice: look a while longer for watchdog or stale reports.
      spin_for(1.0);
      if (probe.watchdog_seen_ns() >= 0)
        r.unexpected_watchdog_ms = (probe.watchdog_seen_ns() - t0) * 1e-6;
      if (probe.stale_seen_ns() >= 0) r.unexpected_stale_ms = (probe.stale_seen_ns() - t0) * 1e-6;
      r.detected_by = "launcher: restart";
      // The killed logger's file: the newest one that existed before the kill.
      std::filesystem::path file;
      for (const auto& p : logs_before)
        if (p.extension() == ".lcmlog" && (file.empty() || p.filename() > file.filename()))
          file = p;
      r.log_file = file.string();
      if (file.empty()) {
        r.error = "no log file of the killed logger in " + (o.work_dir / "logs").string();
      } else {
        try {
          LogReader reader(file);
          long long n = 0;
          while (reader.next()) ++n;
          r.log_events = n;
          r.log_valid_bytes = reader.valid_bytes();
          r.log_file_bytes = reader.file_size();
          r.log_error = reader.error().value_or("");
        } catch (const std::exception& e) {
          r.error = e.what();
        }
      }
      r.walked_again = probe.mode() == controller_status_t::MODE_WALK;
      if (!r.walked_again) r.walked_again = stand_and_walk();
    } else if (r.restarted) {
      // A new robot or controller: wait for its first message (a new controller starts in
      // IDLE; the last status seen is the dead one's), then stand and walk on request.
      const int64_t t_restart = monotonic_ns();
      if (target == "controller")
        spin_until([&] { return probe.mode() == controller_status_t::MODE_IDLE; }, step_ns);
      else
        spin_until([&] { return probe.last_state_ns() > t_restart; }, step_ns);
      r.walked_again = stand_and_walk();
    }
    run.results.push_back(r);
  }
  if (!launcher->poll()) launcher->stop();
  return run;
}

std::string kill_table(const KillRun& run) {
  std::ostringstream o;
  o << "| killed (SIGKILL) | noticed by | after (ms) | restarted by the launcher (ms) | stood and "
       "walked again | other |\n|---|---|---|---|---|---|\n";
  for (const KillResult& r : run.results) {
    std::string other;
    if (r.target == "logger") {
      other = "log " + std::filesystem::path(r.log_file).filename().string() + ": " +
              std::to_string(r.log_events) + " complete events, " +
              std::to_string(r.log_valid_bytes) + " of " + std::to_string(r.log_file_bytes) +
              " bytes" + (r.log_error.empty() ? " (clean end)" : " (then: truncated last event)") +
              "; robot watchdog " + fmt_ms(r.unexpected_watchdog_ms) + ", controller stale " +
              fmt_ms(r.unexpected_stale_ms);
    }
    if (r.target == "launcher") {
      o << "| launcher | its children (PR_SET_PDEATHSIG: SIGTERM) | "
        << (r.children_exited ? fmt_ms(r.children_exit_ms) + " (all exited)" : "NOT ALL EXITED")
        << " | - | - | " << r.children_status << " |\n";
      continue;
    }
    if (!r.error.empty()) other += (other.empty() ? "" : "; ") + std::string("error: ") + r.error;
    o << "| " << r.target << " | " << r.detected_by << " | "
      << (r.target == "logger" ? "-" : fmt_ms(r.detect_ms)) << " | "
      << (r.restarted ? fmt_ms(r.restart_ms) : "NO") << " | " << (r.walked_again ? "yes" : "NO")
      << " | " << other << " |\n";
  }
  return o.str();
}

}  // namespace evoloco
