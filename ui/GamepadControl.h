#pragma once
// The gamepad in the window (docs/user-guide.md, "Gamepad"), polled on the GUI thread at about
// 60 Hz. It works through the window's own controls, so it can do nothing they cannot:
//   - left stick beyond the dead zone, in manual field mode only: the manual field's direction
//     in whole degrees (FieldModeBox::pointManualField: the compass turns and the loop gets it
//     as from the compass). The magnitude stays the Field box's; a stick let go keeps the last
//     direction, as the compass does (Disarm or STOP take the field off).
//   - south (Xbox A) = the Arm action (refused for the same reasons), Back = Disarm, in every
//     mode; east (Xbox B) = the STOP action (Space), in every mode and from any attached pad.
//     A STOP in the same poll as an Arm wins: the Arm is dropped.
// A missing pad, a pad unplugged, or SDL not starting at all is a status line
// (statusChanged: the Control panel's and the status bar's), never an error strip or a dialog.

#include <QObject>
#include <QString>

#include "microsteer/input/Gamepad.h"

class QAction;
class QTimer;

namespace microsteer::ui {

class FieldModeBox;

class GamepadControl : public QObject {
    Q_OBJECT
  public:
    struct Actions {
        QAction* arm{nullptr};
        QAction* disarm{nullptr};
        QAction* stop{nullptr};
    };

    GamepadControl(FieldModeBox& field, Actions actions, QObject* parent = nullptr,
                   input::GamepadOptions options = {});
    ~GamepadControl() override;

    // One poll (the timer calls it; tests may too).
    void poll();
    const input::GamepadReading& reading() const { return reading_; }
    // The Control panel's line (with what the stick does now) and the status bar's short one
    // (which pad, or none).
    const QString& statusText() const { return status_; }
    const QString& deviceText() const { return device_; }
    // What each control does, for the status line's tooltip.
    static QString mapping();

  signals:
    void statusChanged(const QString& status_text, const QString& device_text);

  private:
    QString describe() const;

    FieldModeBox& field_;
    Actions actions_;
    input::Gamepad gamepad_;
    input::GamepadReading reading_;
    QString status_;
    QString device_;
    QTimer* timer_{nullptr};
};

}  // namespace microsteer::ui
