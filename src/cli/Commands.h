#pragma once
// Every microsteer-cli subcommand: one function each, in its own file. Each returns the
// process exit status (0 success, 1 runtime failure, 2 bad usage, 3 a run ended on a fault:
// FaultReport.h) and throws UsageError for a bad flag or value.

#include <ostream>
#include <string>
#include <vector>

namespace microsteer::cli {

using CommandArgs = std::vector<std::string>;

// (one line per command, added with the command's file)
int detectCommand(const CommandArgs& args, std::ostream& out, std::ostream& err);
int runCommand(const CommandArgs& args, std::ostream& out, std::ostream& err);
int trialsCommand(const CommandArgs& args, std::ostream& out, std::ostream& err);
int calibrateCoilsCommand(const CommandArgs& args, std::ostream& out, std::ostream& err);
int calibrateFrameCommand(const CommandArgs& args, std::ostream& out, std::ostream& err);

int listDevicesCommand(const CommandArgs& args, std::ostream& out, std::ostream& err);
int analyzeCommand(const CommandArgs& args, std::ostream& out, std::ostream& err);
int settingsTableCommand(const CommandArgs& args, std::ostream& out, std::ostream& err);
int realismCommand(const CommandArgs& args, std::ostream& out, std::ostream& err);

}  // namespace microsteer::cli
