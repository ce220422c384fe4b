#pragma once
// View > Event log: the session's device event log (core/DeviceEventLog.h) as a table, newest
// at the bottom: UTC time, seconds on the loop's clock since the window opened, severity,
// device, operation, text. It follows the newest event while the table is scrolled to the
// bottom (scrolled up, it stays where the user is); Copy (or Ctrl+C) puts the selected rows,
// or every row when none is selected, on the clipboard as tab-separated text.
//
// poll() reads what is new since the last poll (the window calls it on its refresh timer);
// with nothing new it costs one atomic load. The table keeps the newest kMaxRows events.

#include <QWidget>

#include <memory>

#include "microsteer/core/DeviceEventLog.h"

class QTableView;
class QLabel;
class QPushButton;

namespace microsteer::ui {

class EventLogModel;

class EventLogView : public QWidget {
    Q_OBJECT
  public:
    static constexpr int kMaxRows = 20000;

    // `log` may be null (a loop without one): the view then says so.
    explicit EventLogView(std::shared_ptr<const DeviceEventLog> log, QWidget* parent = nullptr);
    ~EventLogView() override;

    void poll();
    int rowCount() const;
    // The rows as Copy puts them on the clipboard (tab-separated, one line a row, a header).
    QString textOf(bool selected_only) const;
    QTableView* table() const { return table_; }

  private:
    void copyToClipboard();

    DeviceEventCursor cursor_;
    SteadyTime origin_;
    EventLogModel* model_{nullptr};
    QTableView* table_{nullptr};
    QLabel* status_{nullptr};
    QPushButton* copy_{nullptr};
};

}  // namespace microsteer::ui
