// evoloco-launch: starts the configured processes of the stack (simulator, controller, logger,
// optionally evolver and lcm-spy), prefixes every output line with the process name, stops them
// all cleanly on Ctrl-C / SIGTERM, and stops the rest or restarts one when it exits, as the
// config says. See docs/launch.md.
#include <unistd.h>

#include <csignal>
#include <cstdio>

#include "core/config/config.h"
#include "tools/launch/launch_config.h"
#include "tools/launch/supervisor.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace evoloco;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const int status = run_main("evoloco-launch", [&]() -> int {
    Config cfg("evoloco-launch",
               "Starts the stack's processes from one INI file, prefixes each output line with "
               "the process name, stops all on Ctrl-C/SIGTERM (SIGTERM, then SIGKILL after "
               "launch.grace), and on a process exit stops the rest or restarts it "
               "(NAME.on_exit). Exit status: 0 ok, 1 a process failed, 2 usage error, 3 a process "
               "had to be killed, 4 a program could not be started. In program and args, ${bin} "
               "is this program's directory, ${build} its parent, ${source} the project.",
               "config/launch/sim_walk.ini");
    add_launch_options(cfg.options());
    if (!cfg.parse(argc, argv)) return 0;

    Supervisor sup(supervisor_options(cfg));
    for (ProcessSpec& spec : launch_processes(cfg, launcher_dir(), EVOLOCO_SOURCE_DIR)) {
      sup.add(std::move(spec));
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::signal(SIGPIPE, SIG_IGN);
    return sup.run(g_stop);
  });
  return status;
}
