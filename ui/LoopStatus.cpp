#include "LoopStatus.h"

#include <QObject>
#include <QStringList>

#include <algorithm>
#include <cmath>

#include "CoilBackendChoice.h"
#include "SourceChoice.h"

namespace microsteer::ui {
namespace {

// Three GUI polls: a snapshot is never older than one poll when all is well.
constexpr double kMinStall_s = 0.05;
// Before the loop has measured its rate (its first second), a stall needs a full second.
constexpr double kUnknownInterval_s = 1.0 / 3.0;

QString qs(const std::string& s) {
    return QString::fromStdString(s);
}

QString capitalised(QString s) {
    if (!s.isEmpty())
        s[0] = s[0].toUpper();
    return s;
}

QString deviceName(const DeviceFailure& f) {
    return QObject::tr("the %1 %2")
        .arg(QString::fromUtf8(pipeline::toString(f.device)), qs(f.spec));
}

// What to do about a device that did not open, beside what its own message says.
QString remedy(const DeviceFailure& f) {
    switch (f.device) {
        case pipeline::DeviceRole::Source:
            return sourceHint(SourceChoice::fromSpec(f.spec).kind) +
                   QObject::tr(" Fix it in the Source panel and press Start.");
        case pipeline::DeviceRole::Coils:
            return coilHint(CoilBackendChoice::fromSpec(f.spec).backend) +
                   QObject::tr(" Fix it in the Coils panel and press Connect.");
        case pipeline::DeviceRole::SimulatedWorld:
            return QObject::tr("Check the simulated world's values in the Source panel.");
    }
    return {};
}

Liveness assess(const PortState& port, const pipeline::LoopSnapshot* snapshot,
                SteadyClock::duration age) {
    if (port.busy && !port.busy->abandoned)
        return Liveness::Opening;
    switch (port.loop) {
        case PortState::Loop::NeverStarted:
            return Liveness::NothingRuns;
        case PortState::Loop::Failed:
            return Liveness::Failed;
        case PortState::Loop::Stopped:
            return Liveness::Stopped;
        case PortState::Loop::Running:
            break;
    }
    if (!port.has_first_snapshot || snapshot == nullptr)
        return Liveness::Starting;
    if (snapshot->loop_ended)
        return Liveness::Ended;
    return isStalled(*snapshot, age) ? Liveness::Stalled : Liveness::Live;
}

QString progressLine(const PortState& port, SteadyTime now) {
    if (!port.busy)
        return {};
    const double s = std::max(0.0, toSeconds(now - port.busy->since));
    const QString elapsed = QStringLiteral("%1 s").arg(s, 0, 'f', 1);
    if (port.busy->abandoned)
        return QObject::tr("Cancelled; the device is still answering and will be closed … %1")
            .arg(elapsed);
    return QObject::tr("%1 … %2").arg(capitalised(qs(port.busy->text)), elapsed);
}

QString armedText(const TelemetrySample& t) {
    if (t.field_off_reason == FieldOffReason::Arming)
        return QObject::tr("arming… (field off until the coils confirm)");
    if (!t.armed)
        return QObject::tr("disarmed");
    return t.field_on ? QObject::tr("ARMED · field on") : QObject::tr("ARMED · field off");
}

QString coilStatusText(const pipeline::LoopSnapshot& s) {
    QString text = qs(s.coil_description) + "\n";
    text += s.coils.connected ? QObject::tr("connected") : QObject::tr("NOT connected");
    text += s.coils.armed ? QObject::tr(" · armed") : QObject::tr(" · disarmed");
    text += QObject::tr(" · %1 °C").arg(s.coils.temperature_C, 0, 'f', 1);
    return text;
}

// The words for a loop that does not run, the same in every place that shows it.
QString notRunning(Liveness l, const PortState& port) {
    switch (l) {
        case Liveness::Opening:
            return QObject::tr("opening devices");
        case Liveness::Starting:
            return QObject::tr("starting");
        case Liveness::Failed:
            return port.failure
                       ? QObject::tr("stopped: %1 did not open").arg(deviceName(*port.failure))
                       : QObject::tr("stopped");
        case Liveness::Ended:
            return QObject::tr("ended");
        case Liveness::NothingRuns:
            return QObject::tr("not running");
        default:
            return QObject::tr("stopped");
    }
}

void describeDevices(LoopStatus& out, const PortState& port, const pipeline::LoopSnapshot* s) {
    const bool running_snapshot =
        port.loop == PortState::Loop::Running && port.has_first_snapshot && s != nullptr;
    const DeviceFailure* f = port.failure ? &*port.failure : nullptr;
    if (out.liveness == Liveness::Opening) {
        out.coils_line = out.source_line = out.progress_text;
    } else if (running_snapshot) {
        out.coils_line = QObject::tr("Connected: %1.").arg(qs(s->coil_description));
        out.source_line = out.liveness == Liveness::Ended
                              ? QObject::tr("Ended: %1").arg(qs(s->message))
                              : QObject::tr("Running on %1.").arg(qs(s->source_description));
    } else if (out.liveness == Liveness::Starting) {
        out.coils_line = QObject::tr("Connecting to %1…").arg(qs(port.coil_spec));
        out.source_line =
            QObject::tr("Waiting for the first frame from %1…").arg(qs(port.source_spec));
    } else if (out.liveness == Liveness::Failed && f != nullptr) {
        const bool coils = f->device == pipeline::DeviceRole::Coils;
        out.coils_line =
            coils
                ? QObject::tr("Not connected: %1 did not open: %2").arg(qs(f->spec), qs(f->message))
                : QObject::tr(
                      "Not connected: the loop did not start because %1 "
                      "did not open.")
                      .arg(deviceName(*f));
        out.source_line =
            coils
                ? QObject::tr("Stopped: %1 did not open (see the Coils panel).").arg(deviceName(*f))
                : QObject::tr("Stopped: %1 did not open: %2").arg(qs(f->spec), qs(f->message));
    } else {
        out.coils_line =
            QObject::tr("Not connected: the loop is %1.").arg(notRunning(out.liveness, port));
        out.source_line = port.cancelled ? QObject::tr("Cancelled: nothing started.")
                                         : QObject::tr(
                                               "Stopped: coils at zero. Press Start to run "
                                               "again.");
        if (out.liveness == Liveness::NothingRuns)
            out.source_line = QObject::tr("Not running. Press Start.");
    }
}

void describeMeasurements(LoopStatus& out, const PortState& port, const pipeline::LoopSnapshot* s,
                          const SnapshotArrival& arrival) {
    const bool current = port.loop == PortState::Loop::Running && port.has_first_snapshot &&
                         s != nullptr && out.liveness != Liveness::Opening;
    if (s != nullptr) {
        out.fps_tooltip = QObject::tr(
                              "Loop latency, frame available → coil command: median %1 ms, "
                              "p99 %2 ms\n%3")
                              .arg(s->statistics.latency_ms_median, 0, 'f', 2)
                              .arg(s->statistics.latency_ms_p99, 0, 'f', 2)
                              .arg(qs(s->scheduling));
    }
    const QString measured = s == nullptr ? QString()
                                          : QObject::tr("%1 fps · latency %2 ms · dropped %3")
                                                .arg(s->statistics.fps, 0, 'f', 1)
                                                .arg(s->statistics.latency_ms_median, 0, 'f', 1)
                                                .arg(s->statistics.frames_dropped);
    if (out.liveness == Liveness::Live) {
        out.fps_text = measured;
        out.state_text = armedText(s->telemetry);
        out.state_armed = s->telemetry.armed;
        out.coil_text = coilStatusText(*s);
        return;
    }
    if (out.liveness == Liveness::Stalled) {
        const QString since = QObject::tr("stalled since %1").arg(arrival.wall_hhmmss);
        out.fps_text = since + QObject::tr(" (last: %1)").arg(measured);
        out.state_text = armedText(s->telemetry) + " · " + since;
        out.coil_text = coilStatusText(*s) + "\n" + since;
        out.hud_status = since.toStdString();
        return;
    }
    const QString words = notRunning(out.liveness, port);
    out.fps_text = words;
    out.state_text = words;
    out.hud_status = words.toStdString();
    out.coil_text = current ? coilStatusText(*s) + "\n" + words
                            : QObject::tr("Coils not driven: the loop is %1.").arg(words);
}

}  // namespace

double frameInterval_s(const pipeline::LoopSnapshot& snapshot) {
    const double fps = snapshot.statistics.fps;
    return fps > 0.0 && std::isfinite(fps) ? 1.0 / fps : kUnknownInterval_s;
}

bool isStalled(const pipeline::LoopSnapshot& snapshot, SteadyClock::duration age) {
    return toSeconds(age) > std::max(3.0 * frameInterval_s(snapshot), kMinStall_s);
}

QString shownPhase(const TelemetrySample& t, Liveness liveness) {
    if (liveness != Liveness::Live && liveness != Liveness::Stalled)
        return QObject::tr("stopped");
    // Disarmed or stopped, the controller still plans (it keeps its estimate current), but
    // nothing approaches anything: say what the user sees.
    if (!t.armed)
        return QObject::tr("stopped");
    return QString::fromUtf8(t.phase.data(), static_cast<qsizetype>(t.phase.size()));
}

LoopStatus describeLoop(const PortState& port, const pipeline::LoopSnapshot* snapshot,
                        const SnapshotArrival& arrival, SteadyTime now) {
    LoopStatus out;
    out.liveness = assess(port, snapshot, now - arrival.steady);
    out.live = out.liveness == Liveness::Live;
    out.progress_text = progressLine(port, now);
    out.cancellable = port.busy && !port.busy->abandoned;
    describeMeasurements(out, port, snapshot, arrival);
    describeDevices(out, port, snapshot);
    out.simulation_badge = (out.liveness == Liveness::Live || out.liveness == Liveness::Stalled) &&
                           snapshot->simulation;
    if (snapshot != nullptr)
        out.phase = shownPhase(snapshot->telemetry, out.liveness);
    switch (out.liveness) {
        case Liveness::Opening:
            out.view_placeholder = out.progress_text;
            break;
        case Liveness::Starting:
            out.view_placeholder =
                QObject::tr("Waiting for the first frame from %1…").arg(qs(port.source_spec));
            break;
        case Liveness::Failed:
            out.view_placeholder = QObject::tr("Nothing runs: %1").arg(out.source_line);
            break;
        default:
            out.view_placeholder =
                QObject::tr("Nothing runs. Pick a source in the Source panel and press Start.");
            break;
    }
    if (out.liveness == Liveness::Failed && port.failure) {
        const DeviceFailure& f = *port.failure;
        out.error = QObject::tr(
                        "Cannot start: %1 did not open: %2. The loop is stopped, the coils "
                        "are at zero. %3")
                        .arg(deviceName(f), qs(f.message), remedy(f));
    }
    return out;
}

}  // namespace microsteer::ui
