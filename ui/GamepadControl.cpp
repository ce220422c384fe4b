#include "GamepadControl.h"

#include <QAction>
#include <QTimer>

#include <cmath>

#include "FieldModeBox.h"

namespace microsteer::ui {

namespace {

// As the window's own refresh: the display rarely shows more, and a button press waits at most
// one period before it acts (a poll costs about 3 us: docs/architecture.md).
constexpr int kPollPeriod_ms = 16;

// Whole degrees in (-180, 180], as the compass shows them (no "-0", no "-180").
double wholeDegrees(double deg) {
    const double d = std::round(std::remainder(deg, 360.0)) + 0.0;
    return d <= -180.0 ? d + 360.0 : d;
}

}  // namespace

GamepadControl::GamepadControl(FieldModeBox& field, Actions actions, QObject* parent,
                               input::GamepadOptions options)
    : QObject(parent), field_(field), actions_(actions), gamepad_(options) {
    timer_ = new QTimer(this);
    connect(timer_, &QTimer::timeout, this, &GamepadControl::poll);
    // Without SDL there is nothing to poll: the line says why, once.
    if (gamepad_.available())
        timer_->start(kPollPeriod_ms);
    poll();
}

GamepadControl::~GamepadControl() = default;

QString GamepadControl::mapping() {
    return tr(
        "Gamepad: left stick = field direction (manual field mode); A (south) = Arm; "
        "B (east) = STOP, from any pad; Back = Disarm");
}

void GamepadControl::poll() {
    reading_ = gamepad_.poll();
    const input::ButtonPresses& presses = reading_.presses;
    if (presses.stop > 0) {
        if (actions_.stop)
            actions_.stop->trigger();
    } else {
        if (presses.disarm > 0 && actions_.disarm)
            actions_.disarm->trigger();
        if (presses.arm > 0 && actions_.arm)
            actions_.arm->trigger();
    }
    if (reading_.left_stick.direction_deg && field_.manualMode()) {
        // Whole degrees, as the compass shows them: a thumb's tremor below that is not a
        // command, and the loop is not sent the same direction 60 times a second.
        const double deg = wholeDegrees(*reading_.left_stick.direction_deg);
        if (std::abs(std::remainder(deg - field_.settings().manual_direction_deg, 360.0)) >= 0.5)
            field_.pointManualField(deg);
    }
    const QString text = describe();
    const QString device = QString::fromStdString(input::describeGamepad(reading_));
    if (text != status_ || device != device_) {
        status_ = text;
        device_ = device;
        emit statusChanged(status_, device_);
    }
}

QString GamepadControl::describe() const {
    const QString base = QString::fromStdString(input::describeGamepad(reading_));
    if (!reading_.connected)
        return base;
    if (!field_.manualMode())
        return tr("%1 · stick: manual field mode only").arg(base);
    if (reading_.left_stick.direction_deg)
        return tr("%1 · stick → %2°")
            .arg(base)
            .arg(wholeDegrees(*reading_.left_stick.direction_deg));
    return tr("%1 · stick sets the field direction").arg(base);
}

}  // namespace microsteer::ui
