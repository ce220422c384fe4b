// microsteer-cli-full: every command of microsteer-cli, the headless front end of the same
// pipeline the desktop app drives, reading every input format. microsteer-cli (FrontMain.cpp)
// starts this for everything it does not do itself.

#include <array>
#include <iostream>
#include <optional>
#include <string_view>

#include "CommandList.h"
#include "Commands.h"

namespace {

using microsteer::cli::CommandArgs;

struct CommandFunction {
    std::string_view name;
    int (*run)(const CommandArgs& args, std::ostream& out, std::ostream& err);
};

constexpr std::array<CommandFunction, microsteer::cli::kCommandList.size()> kFunctions{{
    {"detect", microsteer::cli::detectCommand},
    {"run", microsteer::cli::runCommand},
    {"trials", microsteer::cli::trialsCommand},
    {"calibrate-coils", microsteer::cli::calibrateCoilsCommand},
    {"calibrate-frame", microsteer::cli::calibrateFrameCommand},
    {"list-devices", microsteer::cli::listDevicesCommand},
    {"analyze", microsteer::cli::analyzeCommand},
    {"settings-table", microsteer::cli::settingsTableCommand},
    {"realism", microsteer::cli::realismCommand},
}};

constexpr bool sameNamesAsTheList() {
    for (std::size_t i = 0; i < kFunctions.size(); ++i)
        if (kFunctions[i].name != microsteer::cli::kCommandList[i].name)
            return false;
    return true;
}
static_assert(sameNamesAsTheList(), "kFunctions and CommandList.h's kCommandList disagree");

}  // namespace

int main(int argc, char** argv) {
    namespace cli = microsteer::cli;
    if (const std::optional<int> status = cli::answerWithoutACommand(argc, argv))
        return *status;
    const std::string_view name = argv[1];
    const CommandArgs args(argv + 2, argv + argc);
    for (const CommandFunction& c : kFunctions) {
        if (c.name == name)
            return cli::runGuarded(
                name, [&] { return c.run(args, std::cout, std::cerr); }, std::cerr);
    }
    return 2;  // unreachable: answerWithoutACommand knows every name of kFunctions
}
