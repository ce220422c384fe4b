#include "LastSession.h"

#include <QSettings>
#include <QString>

#include "microsteer/pipeline/SettingsJson.h"

namespace microsteer::ui {
namespace {
constexpr const char* kKey = "session/settings_json";
}  // namespace

void rememberSession(const pipeline::PipelineSettings& settings) {
    QSettings().setValue(kKey, QString::fromStdString(pipeline::toJson(settings)));
}

RecalledSession recallSession() {
    RecalledSession recalled;
    const QSettings store;
    if (!store.contains(kKey))
        return recalled;
    // An older or damaged entry must not stop the app from starting: report it, use defaults.
    Result<pipeline::PipelineSettings> parsed =
        pipeline::settingsFromJson(store.value(kKey).toString().toStdString());
    if (!parsed) {
        recalled.problem = "the remembered session was ignored (" + parsed.error().message +
                           "); the defaults are used and it is replaced when the window closes";
        return recalled;
    }
    recalled.settings = parsed.value();
    return recalled;
}

}  // namespace microsteer::ui
