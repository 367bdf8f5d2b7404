#include "tools/timing/timing_bench.h"

#include <sched.h>
#include <signal.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

#include <evoloco/policy_select_t.hpp>
#include <nlohmann/json.hpp>

#include "core/process/child_process.h"
#include "core/timing/rate_loop.h"
#include "tools/timing/cpu_load.h"

namespace evoloco {

namespace {

std::map<std::string, std::string> read_report(const std::filesystem::path& file) {
  std::map<std::string, std::string> kv;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    const size_t sp = line.find(' ');
    if (sp == std::string::npos) continue;
    kv[line.substr(0, sp)] = line.substr(sp + 1);
  }
  return kv;
}

std::string scheduling_of(pid_t pid) {
  std::string text;
  const int policy = sched_getscheduler(pid);
  sched_param sp{};
  sched_getparam(pid, &sp);
  text = policy == SCHED_FIFO ? "SCHED_FIFO " + std::to_string(sp.sched_priority)
         : policy == SCHED_RR ? "SCHED_RR " + std::to_string(sp.sched_priority)
                              : std::string("SCHED_OTHER");
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(pid, sizeof set, &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n == 1) {
      for (int c = 0; c < CPU_SETSIZE; ++c)
        if (CPU_ISSET(c, &set)) text += ", CPU " + std::to_string(c);
    } else {
      text += ", any of " + std::to_string(n) + " CPUs";
    }
  }
  return text;
}

void send_select(LcmBus& bus, int8_t command, double heading_deg) {
  policy_select_t m{};
  m.command = command;
  m.by_heading = true;
  m.heading_rad = std::remainder(heading_deg * M_PI / 180.0, 2 * M_PI);
  for (int i = 0; i < 3; ++i) {  // udpm may drop one
    m.seq = i;
    m.utime = wall_utime();
    bus.publish("POLICY_SELECT", m);
  }
}

// The probe's URL: a udpm socket with a 4 MiB receive buffer (as the logger asks for; the
// kernel caps it at net.core.rmem_max). The default 208 KiB hold some 100 ms of the stack's
// traffic, and this VM has stalled a vCPU for that long: the probe then lost datagrams that
// the stack itself had sent and received.
std::string probe_url(const std::string& url) {
  if (url.rfind("udpm://", 0) != 0 || url.find("recv_buf_size") != std::string::npos) return url;
  return url + (url.find('?') == std::string::npos ? "?" : "&") + "recv_buf_size=4194304";
}

std::string read_text_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::ostringstream o;
  o << in.rdbuf();
  return o.str();
}

std::string fmt(double v, int precision = 0) {
  if (std::isnan(v)) return "-";
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(precision);
  o << v;
  return o.str();
}

// A figure as the document records it: null when not finite, an integer when whole, else
// rounded to 3 decimals (the precision of the measurements; the value fmt() prints).
nlohmann::json json_number(double v) {
  if (!std::isfinite(v)) return nullptr;
  if (v == std::floor(v) && std::abs(v) < 1e15) return static_cast<int64_t>(v);
  return std::stod(fmt(v, 3));
}

}  // namespace

std::string machine_text() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  }
  utsname u{};
  uname(&u);
  return model + ", " + std::to_string(sysconf(_SC_NPROCESSORS_ONLN)) + " CPUs, Linux " +
         u.release + " " + u.version;
}

std::string read_loadavg() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

double PhaseResult::number(const std::string& key) const {
  const auto it = controller.find(key);
  if (it == controller.end()) return std::numeric_limits<double>::quiet_NaN();
  try {
    return std::stod(it->second);
  } catch (const std::exception&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

namespace {

// The files of one phase, named after it (spaces -> '-').
struct PhaseFiles {
  std::filesystem::path sim_log, ctrl_log, relay_log, report;
  std::string logs;  // " (logs: ...)", for errors
};

PhaseFiles phase_files(const BenchOptions& o, const std::string& name) {
  std::filesystem::create_directories(o.work_dir);
  std::string tag = name;
  for (char& c : tag)
    if (c == ' ') c = '-';
  PhaseFiles f;
  f.sim_log = o.work_dir / (tag + "-simulator.log");
  f.ctrl_log = o.work_dir / (tag + "-controller.log");
  f.relay_log = o.work_dir / (tag + "-relay.log");
  f.report = o.work_dir / (tag + "-controller-timing.txt");
  std::filesystem::remove(f.report);
  f.logs = " (logs: " + f.sim_log.string() + ", " + f.ctrl_log.string() + ")";
  return f;
}

// Command lines of the phase's processes. With the relay the simulator sits on the robot URL.
std::vector<std::string> simulator_command(const BenchOptions& o) {
  const std::string prio = std::to_string(o.fifo_priority);
  std::vector<std::string> sim_args{(o.bin_dir / "evoloco-simulator").string(),
                                    "--config",
                                    (o.source_dir / "config/simulator.ini").string(),
                                    "--lcm.url",
                                    o.url,
                                    "--lcm.channel_suffix",
                                    o.channel_suffix,
                                    "--sim.mode",
                                    "real-time",
                                    "--sim.report_period",
                                    "0",
                                    "--realtime.fifo_priority",
                                    prio};
  if (o.relay) {
    for (size_t i = 0; i < sim_args.size(); ++i)
      if (sim_args[i] == "--lcm.url") sim_args[i + 1] = o.robot_url;
  }
  sim_args.insert(sim_args.end(), o.simulator_args.begin(), o.simulator_args.end());
  return sim_args;
}

std::vector<std::string> controller_command(const BenchOptions& o,
                                            const std::filesystem::path& report) {
  const std::string prio = std::to_string(o.fifo_priority);
  std::vector<std::string> ctrl_args{(o.bin_dir / "evoloco-controller").string(),
                                     "--config",
                                     (o.source_dir / "config/controller.ini").string(),
                                     "--lcm.url",
                                     o.url,
                                     "--lcm.channel_suffix",
                                     o.channel_suffix,
                                     "--control.mode",
                                     o.control_mode,
                                     "--control.auto_stand",
                                     "true",
                                     "--timing.warmup",
                                     fmt(o.warmup_s, 3),
                                     "--timing.report",
                                     report.string(),
                                     "--realtime.fifo_priority",
                                     prio,
                                     "--realtime.lock_memory",
                                     o.lock_memory ? "true" : "false",
                                     "--realtime.cpu",
                                     std::to_string(o.controller_cpu),
                                     "--control.state_timeout_ms",
                                     fmt(o.state_timeout_ms, 1)};
  if (!o.archive.empty()) {
    ctrl_args.push_back("--archive");
    ctrl_args.push_back(o.archive);
  }
  return ctrl_args;
}

std::vector<std::string> relay_command(const BenchOptions& o) {
  const std::string prio = std::to_string(o.fifo_priority);
  std::vector<std::string> relay_args{(o.bin_dir / "evoloco-lcm-relay").string(),
                                      "--robot-url",
                                      o.robot_url,
                                      "--control-url",
                                      o.url,
                                      "--lcm.channel_suffix",
                                      o.channel_suffix,
                                      "--fifo-priority",
                                      prio};
  relay_args.insert(relay_args.end(), o.relay_args.begin(), o.relay_args.end());
  return relay_args;
}

// The running stack of a phase and what the measurement loop tracks.
struct PhaseStack {
  const BenchOptions& o;
  LcmBus& bus;
  StackProbe& probe;
  StackProbe* robot_probe;  // through the relay only
  ChildProcess& sim;
  ChildProcess& ctrl;
  ChildProcess* relay;
  bool exited() { return ctrl.poll() || sim.poll() || (relay && relay->poll()); }
};

// Start-up: waits for the first state. Returns an error ("" when the state came).
std::string wait_for_first_state(PhaseStack& st) {
  const int64_t t_start = monotonic_ns();
  while (!st.probe.have_state()) {
    st.probe.spin(5);
    if (monotonic_ns() - t_start > 20'000'000'000) return "no ROBOT_STATE within 20 s";
    if (st.ctrl.poll() || st.sim.poll()) return "a process exited during start-up";
  }
  return "";
}

// The measurement: warm-up until measure_from, then records until measure_to while it walks
// the headings, times a blackout and stands up again after faults. Fills r's walked_m,
// stood_again and blackout figures; returns an error ("" on success).
std::string measure(PhaseStack& st, int64_t measure_from, int64_t measure_to, PhaseResult& r) {
  const BenchOptions& o = st.o;
  LcmBus& bus = st.bus;
  StackProbe& probe = st.probe;
  StackProbe* robot_probe = st.robot_probe;
  ChildProcess* relay = st.relay;
  bool walking = false;
  size_t heading = 0;
  int64_t next_heading_ns = 0;
  double last_x = 0, last_y = 0;
  int64_t last_pos_ns = 0;
  int64_t last_stand_ns = 0;
  int64_t blackout_ns = -1;
  while (monotonic_ns() < measure_to) {
    probe.spin(2);
    if (robot_probe) robot_probe->spin(0);
    const int64_t now = monotonic_ns();
    if (st.exited()) return "a process exited during the run";
    if (relay && o.blackout_at_s >= 0 && blackout_ns < 0 &&
        now >= measure_from + static_cast<int64_t>(o.blackout_at_s * 1e9)) {
      blackout_ns = monotonic_ns();
      probe.arm_detection(blackout_ns);
      robot_probe->arm_detection(blackout_ns);
      kill(relay->pid(), SIGUSR1);
    }
    if (blackout_ns >= 0 && probe.stale_seen_ns() >= 0 &&
        probe.mode() == controller_status_t::MODE_STAND)
      r.stood_again = true;
    if (!probe.recording() && now >= measure_from) {
      if (probe.mode() < 0) return "no CONTROLLER_STATUS by the end of the warm-up";
      probe.set_recording(true);
      last_x = probe.state().base_pos_world[0];
      last_y = probe.state().base_pos_world[1];
      last_pos_ns = now;
    }
    // After a fault (counted in the figures) stand up again and go on, at most every 2 s.
    if (probe.mode() == controller_status_t::MODE_DAMP && now - last_stand_ns > 2'000'000'000) {
      send_select(bus, policy_select_t::COMMAND_STAND, 0);
      last_stand_ns = now;
      walking = false;
    }
    if (!o.archive.empty() && !o.headings_deg.empty()) {
      if (!walking && probe.mode() == controller_status_t::MODE_STAND) {
        walking = true;
        next_heading_ns = now;
      }
      if (walking && now >= next_heading_ns) {
        send_select(bus, policy_select_t::COMMAND_WALK, o.headings_deg[heading]);
        heading = (heading + 1) % o.headings_deg.size();
        next_heading_ns = now + static_cast<int64_t>(o.heading_s * 1e9);
      }
    }
    if (probe.recording() && now - last_pos_ns > 50'000'000) {
      const double x = probe.state().base_pos_world[0], y = probe.state().base_pos_world[1];
      r.walked_m += std::hypot(x - last_x, y - last_y);
      last_x = x;
      last_y = y;
      last_pos_ns = now;
    }
  }
  probe.set_recording(false);
  if (blackout_ns >= 0) {
    if (robot_probe->watchdog_seen_ns() >= 0)
      r.blackout_watchdog_ms = (robot_probe->watchdog_seen_ns() - blackout_ns) * 1e-6;
    if (probe.stale_seen_ns() >= 0)
      r.blackout_stale_ms = (probe.stale_seen_ns() - blackout_ns) * 1e-6;
  }
  return "";
}

}  // namespace

PhaseResult run_phase(const BenchOptions& o, const std::string& name, int load_workers) {
  // Set-up: result, files, probes (through the relay, the robot's own side too: a blackout
  // also hides the states that carry FLAG_WATCHDOG from the control side, so the robot's
  // damping is timed where it happens), CPU load.
  PhaseResult r;
  r.name = name;
  r.load_workers = load_workers;
  r.relay = o.relay;
  r.loadavg_start = read_loadavg();
  const PhaseFiles files = phase_files(o, name);
  LcmBus bus({probe_url(o.url), o.channel_suffix});
  StackProbe probe(bus, static_cast<size_t>(o.duration_s * 1000 * 1.2 + 1000));
  std::unique_ptr<LcmBus> robot_bus;
  std::unique_ptr<StackProbe> robot_probe;
  if (o.relay) {
    robot_bus = std::make_unique<LcmBus>(BusOptions{probe_url(o.robot_url), o.channel_suffix});
    robot_probe = std::make_unique<StackProbe>(*robot_bus, 1000);
  }
  const auto load = std::make_unique<CpuLoad>(load_workers);

  // The stack: relay, simulator (pinned when asked), controller.
  std::unique_ptr<ChildProcess> relay;
  if (o.relay)
    relay = std::make_unique<ChildProcess>(relay_command(o), logged_child(files.relay_log));
  ChildProcess sim(simulator_command(o), logged_child(files.sim_log));
  if (o.simulator_cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(o.simulator_cpu, &set);
    sched_setaffinity(sim.pid(), sizeof set, &set);  // checked below through scheduling_of
  }
  ChildProcess ctrl(controller_command(o, files.report), logged_child(files.ctrl_log));
  PhaseStack stack{o, bus, probe, robot_probe.get(), sim, ctrl, relay.get()};

  // Tear-down: stop the processes (relay last) and take its summary.
  const auto stop_all = [&] {
    r.controller_exit = ctrl.stop();
    r.simulator_exit = sim.stop();
    if (relay) {
      r.relay_exit = relay->stop();
      std::string text = read_text_file(files.relay_log);
      const size_t at = text.rfind("evoloco-lcm-relay: exit");
      r.relay_summary = at == std::string::npos ? text : text.substr(at);
    }
    r.loadavg_end = read_loadavg();
  };
  const auto fail = [&](const std::string& why) {
    r.error = why + files.logs;
    stop_all();
    return r;
  };

  // Start-up (a state), then the warm-up (stand-up included) and the measurement.
  if (const std::string e = wait_for_first_state(stack); !e.empty()) return fail(e);
  r.simulator_scheduling = scheduling_of(sim.pid());
  const int64_t measure_from = probe.first_state_ns() + static_cast<int64_t>(o.warmup_s * 1e9);
  const int64_t measure_to = measure_from + static_cast<int64_t>(o.duration_s * 1e9);
  if (const std::string e = measure(stack, measure_from, measure_to, r); !e.empty()) return fail(e);
  stop_all();

  // Figures.
  r.probe = probe.figures();
  if (r.probe.statuses > 0) r.status_overruns = probe.status().overruns;
  r.latency_us = summarize(r.probe.latency_us);
  r.bus_latency_us = summarize(r.probe.bus_latency_us);
  r.command_period_us = summarize(r.probe.command_period_us);
  r.controller = read_report(files.report);
  if (r.controller.empty())
    r.error = "evoloco-controller wrote no timing report " + files.report.string();
  if (r.controller_exit != 0 || r.simulator_exit != 0) {
    r.error = "exit status controller " + std::to_string(r.controller_exit) + ", simulator " +
              std::to_string(r.simulator_exit) + files.logs;
  }
  return r;
}

std::string results_table(const std::vector<PhaseResult>& phases) {
  std::vector<std::pair<std::string, std::vector<std::string>>> rows;
  const auto row = [&](const std::string& label, auto&& cell) {
    std::vector<std::string> cells;
    for (const auto& p : phases) cells.push_back(cell(p));
    rows.emplace_back(label, cells);
  };
  const auto triple = [](const PhaseResult& p, const std::string& key) {
    return fmt(p.number(key + ".p50")) + " / " + fmt(p.number(key + ".p99")) + " / " +
           fmt(p.number(key + ".max"));
  };
  const auto stats = [](const SampleStats& s) {
    return s.count ? fmt(s.p50) + " / " + fmt(s.p99) + " / " + fmt(s.max) : std::string("-");
  };
  row("load average (1/5/15 min) at start", [](const PhaseResult& p) { return p.loadavg_start; });
  row("controller scheduling", [](const PhaseResult& p) {
    const auto get = [&](const char* k) {
      const auto it = p.controller.find(k);
      return it == p.controller.end() ? std::string("?") : it->second;
    };
    return get("realtime.fifo") + ", " + get("realtime.memory") + ", " + get("realtime.affinity");
  });
  row("simulator scheduling", [](const PhaseResult& p) { return p.simulator_scheduling; });
  row("ticks measured", [](const PhaseResult& p) { return fmt(p.number("ticks")); });
  row("mean rate (Hz)", [](const PhaseResult& p) { return fmt(p.number("rate_hz"), 2); });
  row("overruns (periods skipped)", [](const PhaseResult& p) { return fmt(p.number("overruns")); });
  row("period p50 / p99 / max (us)", [&](const PhaseResult& p) { return triple(p, "period_us"); });
  row("wake-up lateness p50 / p99 / max (us)",
      [&](const PhaseResult& p) { return triple(p, "lateness_us"); });
  row("compute per tick p50 / p99 / max (us)",
      [&](const PhaseResult& p) { return triple(p, "compute_us"); });
  row("state-to-command latency over LCM p50 / p99 / max (us)",
      [&](const PhaseResult& p) { return stats(p.latency_us); });
  row("the same from LCM receive timestamps p50 / p99 / max (us)",
      [&](const PhaseResult& p) { return stats(p.bus_latency_us); });
  row("command inter-arrival at the bus p50 / p99 / max (us)",
      [&](const PhaseResult& p) { return stats(p.command_period_us); });
  row("states / commands received", [](const PhaseResult& p) {
    return std::to_string(p.probe.states) + " / " + std::to_string(p.probe.commands);
  });
  row("states answered by a command", [](const PhaseResult& p) {
    return p.probe.states ? fmt(100.0 * p.probe.states_answered / p.probe.states, 1) + " %"
                          : std::string("-");
  });
  row("lost states / commands / undecodable", [](const PhaseResult& p) {
    return std::to_string(p.probe.states_missing) + " / " +
           std::to_string(p.probe.commands_missing) + " / " + std::to_string(p.probe.undecodable);
  });
  row("robot: rejected commands / watchdog states", [](const PhaseResult& p) {
    return std::to_string(p.probe.rejected_commands) + " / " +
           std::to_string(p.probe.watchdog_states);
  });
  row("controller faults", [](const PhaseResult& p) {
    return p.probe.faults ? fault_names(p.probe.faults) + " (" + p.probe.fault_text + ")"
                          : std::string("none");
  });
  row("base path walked in the window (m)",
      [](const PhaseResult& p) { return fmt(p.walked_m, 2); });
  row("robot: watchdog trips / falls", [](const PhaseResult& p) {
    return std::to_string(p.probe.watchdog_trips) + " / " + std::to_string(p.probe.falls);
  });
  row("controller: stale-state faults",
      [](const PhaseResult& p) { return std::to_string(p.probe.stale_faults); });
  row("lowest trunk height (m)", [](const PhaseResult& p) {
    return p.probe.states ? fmt(p.probe.min_base_z_m, 3) : std::string("-");
  });
  row("trunk drift, window start to end (m)", [](const PhaseResult& p) {
    return fmt(std::hypot(p.probe.end_xy_m[0] - p.probe.start_xy_m[0],
                          p.probe.end_xy_m[1] - p.probe.start_xy_m[1]),
               3);
  });
  if (std::any_of(phases.begin(), phases.end(), [](const PhaseResult& p) { return p.relay; })) {
    row("survived (no fall, no tilt/low-base fault)", [](const PhaseResult& p) {
      const int32_t hard = int32_t{controller_status_t::FAULT_TILT} +
                           controller_status_t::FAULT_LOW_BASE + controller_status_t::FAULT_ROBOT;
      return p.fell() || (p.probe.faults & hard) ? std::string("FELL") : std::string("yes");
    });
  }
  if (std::any_of(phases.begin(), phases.end(), [](const PhaseResult& p) {
        return p.blackout_stale_ms >= 0 || p.blackout_watchdog_ms >= 0;
      })) {
    row("blackout: robot watchdog (robot side) / stale fault (controller side) after (ms)",
        [](const PhaseResult& p) {
          const auto ms = [](double v) { return v < 0 ? std::string("not seen") : fmt(v, 1); };
          return ms(p.blackout_watchdog_ms) + " / " + ms(p.blackout_stale_ms);
        });
    row("blackout: stood again on request", [](const PhaseResult& p) {
      return p.stood_again ? std::string("yes") : std::string("no");
    });
  }
  std::ostringstream o;
  o << "| figure |";
  for (const auto& p : phases) o << " " << p.name << " |";
  o << "\n|---|";
  for (size_t i = 0; i < phases.size(); ++i) o << "---|";
  o << "\n";
  for (const auto& [label, cells] : rows) {
    o << "| " << label << " |";
    for (const auto& c : cells) o << " " << c << " |";
    o << "\n";
  }
  return o.str();
}

std::string results_json(const std::vector<PhaseResult>& phases, const std::string& command,
                         const BenchOptions& options) {
  using nlohmann::ordered_json;
  const auto stats = [](const SampleStats& s) {
    return ordered_json{{"count", s.count},
                        {"mean", json_number(s.mean)},
                        {"p50", json_number(s.p50)},
                        {"p99", json_number(s.p99)},
                        {"max", json_number(s.max)}};
  };
  ordered_json doc = {{"command", command},
                      {"machine", machine_text()},
                      {"duration_s", json_number(options.duration_s)},
                      {"warmup_s", json_number(options.warmup_s)},
                      {"archive", options.archive},
                      {"phases", ordered_json::array()}};
  for (const PhaseResult& p : phases) {
    ordered_json controller = ordered_json::object();
    for (const auto& [k, v] : p.controller) {
      const double d = p.number(k);
      if (k.rfind("realtime.", 0) == 0 && k.find("_applied") == std::string::npos)
        controller[k] = v;
      else if (k.find("_applied") != std::string::npos)
        controller[k] = v == "1";
      else if (std::isfinite(d))
        controller[k] = json_number(d);
      else
        controller[k] = v;
    }
    const ProbeFigures& f = p.probe;
    const ordered_json bus = {{"window_s", json_number(f.window_s())},
                              {"latency_us", stats(p.latency_us)},
                              {"bus_latency_us", stats(p.bus_latency_us)},
                              {"command_period_us", stats(p.command_period_us)},
                              {"states", f.states},
                              {"commands", f.commands},
                              {"statuses", f.statuses},
                              {"states_missing", f.states_missing},
                              {"commands_missing", f.commands_missing},
                              {"undecodable", f.undecodable},
                              {"states_answered", f.states_answered},
                              {"unmatched_commands", f.unmatched_commands},
                              {"rejected_commands", f.rejected_commands},
                              {"watchdog_states", f.watchdog_states},
                              {"fallen_states", f.fallen_states},
                              {"watchdog_trips", f.watchdog_trips},
                              {"falls", f.falls},
                              {"stale_faults", f.stale_faults},
                              {"min_base_z_m", json_number(f.states ? f.min_base_z_m : NAN)},
                              {"drift_m", json_number(std::hypot(f.end_xy_m[0] - f.start_xy_m[0],
                                                                 f.end_xy_m[1] - f.start_xy_m[1]))},
                              {"controller_faults", f.faults},
                              {"fault_text", f.fault_text}};
    doc["phases"].push_back({{"name", p.name},
                             {"load_workers", p.load_workers},
                             {"ok", p.ok()},
                             {"error", p.error},
                             {"loadavg_start", p.loadavg_start},
                             {"loadavg_end", p.loadavg_end},
                             {"simulator_scheduling", p.simulator_scheduling},
                             {"controller", controller},
                             {"bus", bus},
                             {"walked_m", json_number(p.walked_m)},
                             {"relay", p.relay},
                             {"relay_exit", p.relay_exit},
                             {"relay_summary", p.relay_summary},
                             {"blackout_watchdog_ms", json_number(p.blackout_watchdog_ms)},
                             {"blackout_stale_ms", json_number(p.blackout_stale_ms)},
                             {"stood_again", p.stood_again},
                             {"controller_exit", p.controller_exit},
                             {"simulator_exit", p.simulator_exit}});
  }
  return doc.dump(2) + "\n";
}

}  // namespace evoloco
