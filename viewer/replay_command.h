#pragma once
/// @file
/// `evoloco-log view LOG --out PAGE.html`: one self-contained HTML page that replays the log
/// in 3D (viewer/replay_page.h). Takes the subcommand's argv as logger/log_commands.h builds
/// it; returns 0, or 1 when the log is truncated or corrupt (the page holds the events before
/// the damage); bad usage throws ConfigError.
namespace evoloco {

int log_view_command(int argc, const char* const* argv);

}  // namespace evoloco
