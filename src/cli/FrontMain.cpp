// microsteer-cli: the headless front end of the same pipeline the desktop app drives.
//
// Batch users call `microsteer-cli detect` once per file, so its start-up matters: this
// executable links only the vision code, OpenCV's core and imgproc, libpng and libtiff, and
// runs `--help`, every command's `--help` for detect, and detect on PNG/TIFF images itself.
// Everything else (the other commands, videos, recordings, other image formats) it hands to
// microsteer-cli-full beside it with exec, so the process, its signals and its exit status
// stay the same. docs/performance.md, "Start-up", has the figures.

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string_view>
#include <system_error>

#include "CommandList.h"
#include "DetectCommand.h"
#include "FrontDetectInput.h"

namespace {

namespace fs = std::filesystem;

// microsteer-cli-full in this executable's own folder (a build tree or an installed bin/).
fs::path fullExecutable() {
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    return (ec ? fs::path{} : self.parent_path()) / "microsteer-cli-full";
}

int runFullCli(char** argv) {
    const fs::path full = fullExecutable();
    std::cout.flush();
    std::cerr.flush();
    ::execv(full.c_str(), argv);
    std::cerr << "microsteer-cli: cannot start " << full.string() << " (" << std::strerror(errno)
              << "); it carries every command but detect on PNG/TIFF and belongs beside "
                 "microsteer-cli\n";
    return 1;
}

}  // namespace

int main(int argc, char** argv) {
    namespace cli = microsteer::cli;
    if (const std::optional<int> status = cli::answerWithoutACommand(argc, argv))
        return *status;
    const std::string_view name = argv[1];
    if (name == "detect") {
        const cli::CommandArgs args(argv + 2, argv + argc);
        try {
            return cli::runGuarded(
                name,
                [&] { return cli::detectWith(args, std::cout, std::cerr, cli::openPngTiffFrames); },
                std::cerr);
        } catch (const cli::NeedsFullCli&) {
            // nothing was written yet: the full executable starts the command afresh
        }
    }
    return runFullCli(argv);
}
