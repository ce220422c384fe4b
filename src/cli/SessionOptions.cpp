#include "SessionOptions.h"

#include "microsteer/pipeline/SettingsJson.h"
#include "microsteer/pipeline/SettingsRanges.h"
#include "microsteer/sim/WorldPreset.h"

namespace microsteer::cli {

void addDeviceOptions(ArgParser& parser) {
    parser.option("config", "FILE", "settings JSON (as the GUI's Session > Export writes)")
        .option("source", "SPEC",
                "frame source: sim | opencv:N | opencv:PIPELINE | file:PATH | images:PATTERN | "
                "genicam:ID | genicam:fake | replay:RECORDING (a raw recording's video, sidecar or "
                "stem)",
                "sim")
        .option("coils", "SPEC", "coil driver: sim | tty:PATH | usb:VID:PID[:SERIAL]", "sim")
        .option("protocol", "NAME",
                "amplifier protocol for tty/usb: v1 | serialtransfer (the lab's main_new_arduino) "
                "| serialtransfer-main2 (its older main2: never replies, nothing is confirmed)",
                "v1")
        .option("baud", "N",
                "serial baud rate for tty coils (0: the protocol's, v1 115200, serialtransfer "
                "500000, serialtransfer-main2 115200)",
                "0")
        .option("full-scale-A", "A",
                "SerialTransfer firmware: every coil's current at duty 1 (coils.full_scale_A; "
                "the calibration file's full_scale_A wins)")
        .option("um-per-px", "X",
                "micrometres per pixel of a real camera (the simulator knows its own)")
        .option("fps", "F",
                "frame rate: the simulated camera's, or an image sequence's timestamps "
                "(simulation.fps and source.fps)")
        .option("seed", "N", "seed of the simulated world (same seed, same run)")
        .option("world", "default|realistic",
                "the simulated picture's preset, over --config (docs/simulation.md)");
}

namespace {

// "--fps, --config: " for an error in settings that these flags set.
std::string flagsNamed(const ArgParser& p) {
    std::string named;
    for (const char* flag :
         {"config", "source", "coils", "protocol", "baud", "full-scale-A", "um-per-px", "fps"}) {
        if (p.given(flag))
            named += (named.empty() ? "--" : ", --") + std::string(flag);
    }
    return named.empty() ? "" : named + ": ";
}

}  // namespace

pipeline::PipelineSettings settingsFromOptions(const ArgParser& p) {
    pipeline::PipelineSettings s;
    if (const auto config = p.find("config")) {
        Result<pipeline::PipelineSettings> loaded = pipeline::settingsFromJsonFile(*config);
        if (!loaded)
            throw UsageError("--config: " + loaded.error().message);
        s = loaded.value();
    }
    if (p.given("source") || !p.given("config"))
        s.source.spec = p.get("source");
    if (p.given("coils") || !p.given("config"))
        s.coils.spec = p.get("coils");
    if (p.given("protocol"))
        s.coils.protocol = p.get("protocol");
    if (p.given("baud")) {
        // Kept in range of an int here; the settings' own range is checked below.
        const long long baud = p.getInt("baud");
        s.coils.baud = static_cast<int>(std::clamp<long long>(baud, -1, 1'000'000'000));
    }
    if (p.given("full-scale-A"))
        s.coils.full_scale_A.fill(p.getDouble("full-scale-A"));
    if (p.given("um-per-px"))
        s.source.um_per_px = p.getDouble("um-per-px");
    if (p.given("fps")) {
        const double fps = p.getDouble("fps");
        s.source.fps = fps;
        s.simulation.fps = fps;
    }
    if (p.given("seed")) {
        const long long seed = p.getInt("seed");
        if (seed < 0)
            throw UsageError("--seed must be a non-negative whole number, got " +
                             std::to_string(seed));
        s.simulation.seed = static_cast<std::uint64_t>(seed);
    }
    if (const auto world = p.find("world")) {
        const std::optional<sim::WorldPreset> preset = sim::parseWorldPreset(*world);
        if (!preset)
            throw UsageError("--world must be default or realistic, got '" + *world + "'");
        sim::applyWorldPreset(*preset, s.simulation);
    }
    // The same ranges as a settings file (docs/settings.md): a flag is a setting too.
    if (Result<void> valid = pipeline::validateSettings(s); !valid)
        throw UsageError(flagsNamed(p) + valid.error().message);
    return s;
}

}  // namespace microsteer::cli
