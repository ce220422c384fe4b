#include "SessionFile.h"

#include <fstream>

#include "microsteer/pipeline/SettingsJson.h"

namespace microsteer::ui {
namespace {

// The settings have no operator==; their JSON is a faithful comparison of the device parts.
std::string deviceJson(const pipeline::PipelineSettings& s) {
    pipeline::PipelineSettings devices;
    devices.source = s.source;
    devices.simulation = s.simulation;
    devices.coils = s.coils;
    return pipeline::toJson(devices);
}

}  // namespace

Result<void> exportSettings(const LoopPort& loop, const QString& path) {
    const std::filesystem::path file = path.toStdString();
    std::ofstream out(file, std::ios::trunc);
    out << pipeline::toJson(loop.settings());
    out.close();
    if (!out) {
        return Error{ErrorCategory::Fatal, "cannot write settings to " + file.string() +
                                               ": check the folder exists and is writable"};
    }
    return {};
}

Result<ImportOutcome> importSettings(LoopPort& loop, const QString& path) {
    const pipeline::PipelineSettings current = loop.settings();
    auto loaded = pipeline::settingsFromJsonFile(path.toStdString(), current);
    if (!loaded) {
        return loaded.error();
    }
    ImportOutcome outcome;
    outcome.settings = loaded.value();
    if (deviceJson(outcome.settings) != deviceJson(current)) {
        // The port opens the new devices on its worker; whether they open, the window shows.
        loop.restart(outcome.settings);
        outcome.restarted = true;
    } else {
        loop.applyControllerSettings(outcome.settings.control);
        loop.applyTrackingSettings(outcome.settings.tracking);
        // A script is a file to open, not a setting: an imported scripted mode waits for one.
        loop.applyFieldMode(outcome.settings.field, nullptr);
    }
    return outcome;
}

}  // namespace microsteer::ui
