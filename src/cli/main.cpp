// microsteer-cli: the headless front end of the same pipeline the desktop app drives.

#include <array>
#include <exception>
#include <iostream>
#include <string_view>

#include "ArgParser.h"
#include "Commands.h"

namespace {

using microsteer::cli::CommandArgs;

struct Command {
    std::string_view name;
    std::string_view summary;
    int (*run)(const CommandArgs& args, std::ostream& out, std::ostream& err);
};

// Add a line here for every command of Commands.h.
constexpr std::array<Command, 9> kCommands{{
    {"detect", "find and link particles in a video or image sequence (CSV out)",
     microsteer::cli::detectCommand},
    {"run", "run the closed loop headless on a source and coils; print statistics",
     microsteer::cli::runCommand},
    {"trials", "closed-loop trials in the simulated world, summarised in one table",
     microsteer::cli::trialsCommand},
    {"calibrate-coils", "fit the coil actuation matrix from Hall-probe measurements (CSV -> JSON)",
     microsteer::cli::calibrateCoilsCommand},
    {"calibrate-frame",
     "find the camera-to-coil rotation and mirror from the robot's motion (writes settings)",
     microsteer::cli::calibrateFrameCommand},
    {"list-devices", "list serial ports and USB devices (VID:PID, strings) usable as coils",
     microsteer::cli::listDevicesCommand},
    {"analyze", "metrics of a recorded run from its telemetry CSV; --plot writes a PNG",
     microsteer::cli::analyzeCommand},
    {"settings-table", "every setting's range and default, as the table in docs/settings.md",
     microsteer::cli::settingsTableCommand},
    {"realism", "background spectrum and bead profile: real bright-field vs simulated frames",
     microsteer::cli::realismCommand},
}};

void printUsage(std::ostream& out) {
    out << "usage: microsteer-cli <command> [flags]   (microsteer-cli <command> --help for its "
           "flags)\n\n"
           "commands:\n";
    for (const Command& c : kCommands)
        out << "  " << c.name << "\n      " << c.summary << "\n";
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        printUsage(std::cerr);
        return 2;
    }
    const std::string_view name = argv[1];
    if (name == "--help" || name == "-h" || name == "help") {
        printUsage(std::cout);
        return 0;
    }
    for (const Command& c : kCommands) {
        if (c.name != name)
            continue;
        const CommandArgs args(argv + 2, argv + argc);
        try {
            return c.run(args, std::cout, std::cerr);
        } catch (const microsteer::cli::UsageError& e) {
            std::cerr << "microsteer-cli: " << e.what() << "\n";
            return 2;
        } catch (const std::exception& e) {
            std::cerr << "microsteer-cli " << name << ": " << e.what() << "\n";
            return 1;
        }
    }
    std::cerr << "microsteer-cli: unknown command '" << name
              << "' (microsteer-cli --help lists them)\n";
    return 2;
}
