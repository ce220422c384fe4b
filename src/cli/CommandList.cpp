#include "CommandList.h"

#include <exception>
#include <iostream>

#include "ArgParser.h"
#include "DetectCommand.h"

namespace microsteer::cli {

namespace {

bool isCommand(std::string_view name) {
    for (const CommandInfo& c : kCommandList)
        if (c.name == name)
            return true;
    return false;
}

void printUsage(std::ostream& out) {
    out << "usage: microsteer-cli <command> [flags]   (microsteer-cli <command> --help for its "
           "flags)\n\n"
           "commands:\n";
    for (const CommandInfo& c : kCommandList)
        out << "  " << c.name << "\n      " << c.summary << "\n";
}

}  // namespace

std::optional<int> answerWithoutACommand(int argc, char** argv) {
    if (argc < 2) {
        printUsage(std::cerr);
        return 2;
    }
    const std::string_view name = argv[1];
    if (name == "--help" || name == "-h" || name == "help") {
        printUsage(std::cout);
        return 0;
    }
    if (!isCommand(name)) {
        std::cerr << "microsteer-cli: unknown command '" << name
                  << "' (microsteer-cli --help lists them)\n";
        return 2;
    }
    return std::nullopt;
}

int runGuarded(std::string_view name, const std::function<int()>& command, std::ostream& err) {
    try {
        return command();
    } catch (const NeedsFullCli&) {
        throw;
    } catch (const UsageError& e) {
        err << "microsteer-cli: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        err << "microsteer-cli " << name << ": " << e.what() << "\n";
        return 1;
    }
}

}  // namespace microsteer::cli
