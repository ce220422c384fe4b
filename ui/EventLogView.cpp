#include "EventLogView.h"

#include <QAbstractTableModel>
#include <QAction>
#include <QApplication>
#include <QClipboard>
#include <QColor>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QScrollBar>
#include <QTableView>
#include <QVBoxLayout>

#include <algorithm>
#include <deque>

namespace microsteer::ui {

// The rows of the table: the newest kMaxRows events, oldest first.
class EventLogModel : public QAbstractTableModel {
  public:
    enum Column { Time, LoopSeconds, Severity, Device, Operation, Text, ColumnCount };

    EventLogModel(SteadyTime origin, QObject* parent)
        : QAbstractTableModel(parent), origin_(origin) {}

    int rowCount(const QModelIndex& parent = {}) const override {
        return parent.isValid() ? 0 : static_cast<int>(rows_.size());
    }
    int columnCount(const QModelIndex& parent = {}) const override {
        return parent.isValid() ? 0 : ColumnCount;
    }

    QVariant headerData(int section, Qt::Orientation orientation, int role) const override {
        if (orientation != Qt::Horizontal || role != Qt::DisplayRole)
            return {};
        static const char* const kTitles[ColumnCount] = {"Time (UTC)", "Loop s",    "Severity",
                                                         "Device",     "Operation", "Text"};
        return QString::fromUtf8(kTitles[section]);
    }

    QVariant data(const QModelIndex& index, int role) const override {
        if (!index.isValid() || index.row() >= rowCount())
            return {};
        const DeviceEvent& e = rows_[static_cast<std::size_t>(index.row())];
        if (role == Qt::ForegroundRole) {
            if (e.severity == EventSeverity::Fault)
                return QColor(0xff, 0x6b, 0x6b);
            if (e.severity == EventSeverity::Warning)
                return QColor(0xf0, 0xb4, 0x29);
            return {};
        }
        if (role == Qt::ToolTipRole && index.column() == Text)
            return text(e, Text);
        if (role != Qt::DisplayRole)
            return {};
        return text(e, index.column());
    }

    QString text(const DeviceEvent& e, int column) const {
        const auto fromView = [](std::string_view v) {
            return QString::fromUtf8(v.data(), static_cast<qsizetype>(v.size()));
        };
        switch (column) {
            case Time:
                return QString::fromStdString(formatUtcMilliseconds(e.wall_time));
            case LoopSeconds:
                return QString::number(toSeconds(e.steady_time - origin_), 'f', 3);
            case Severity:
                return fromView(toString(e.severity));
            case Device:
                return fromView(e.device.view());
            case Operation:
                return fromView(e.operation.view());
            case Text:
                return fromView(e.text.view());
        }
        return {};
    }

    void add(const std::vector<DeviceEvent>& events) {
        if (events.empty())
            return;
        const int overflow =
            static_cast<int>(rows_.size() + events.size()) - EventLogView::kMaxRows;
        if (overflow > 0) {
            const int drop = std::min(overflow, static_cast<int>(rows_.size()));
            if (drop > 0) {
                beginRemoveRows({}, 0, drop - 1);
                rows_.erase(rows_.begin(), rows_.begin() + drop);
                endRemoveRows();
            }
        }
        const std::size_t skip = events.size() > std::size_t(EventLogView::kMaxRows)
                                     ? events.size() - EventLogView::kMaxRows
                                     : 0;
        const int first = rowCount();
        beginInsertRows({}, first, first + static_cast<int>(events.size() - skip) - 1);
        rows_.insert(rows_.end(), events.begin() + static_cast<std::ptrdiff_t>(skip), events.end());
        endInsertRows();
    }

    const DeviceEvent& row(int r) const { return rows_[static_cast<std::size_t>(r)]; }

  private:
    SteadyTime origin_;
    std::deque<DeviceEvent> rows_;
};

EventLogView::EventLogView(std::shared_ptr<const DeviceEventLog> log, QWidget* parent)
    : QWidget(parent), cursor_(std::move(log)), origin_(SteadyClock::now()) {
    setObjectName("eventLogView");
    model_ = new EventLogModel(origin_, this);
    table_ = new QTableView(this);
    table_->setObjectName("eventLogTable");
    table_->setModel(model_);
    table_->setSelectionBehavior(QAbstractItemView::SelectRows);
    table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    table_->setWordWrap(false);
    table_->verticalHeader()->hide();
    table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 6);
    table_->horizontalHeader()->setStretchLastSection(true);
    table_->setColumnWidth(EventLogModel::Time,
                           table_->fontMetrics().horizontalAdvance("2026-12-24T00:00:00.000Z  "));
    table_->setColumnWidth(EventLogModel::LoopSeconds, 80);
    table_->setColumnWidth(EventLogModel::Severity, 70);
    table_->setColumnWidth(EventLogModel::Device, 200);
    table_->setColumnWidth(EventLogModel::Operation, 120);

    status_ = new QLabel(this);
    status_->setObjectName("eventLogStatus");
    copy_ = new QPushButton(tr("Copy"), this);
    copy_->setObjectName("eventLogCopy");
    copy_->setToolTip(tr("The selected rows, or all rows, as tab-separated text (Ctrl+C)"));
    connect(copy_, &QPushButton::clicked, this, &EventLogView::copyToClipboard);
    auto* copy_action = new QAction(this);
    copy_action->setShortcut(QKeySequence::Copy);
    copy_action->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    connect(copy_action, &QAction::triggered, this, &EventLogView::copyToClipboard);
    addAction(copy_action);

    auto* bottom = new QHBoxLayout;
    bottom->addWidget(status_, 1);
    bottom->addWidget(copy_);
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);
    layout->addWidget(table_, 1);
    layout->addLayout(bottom);
    status_->setText(cursor_.log() ? tr("No device events yet")
                                   : tr("This loop keeps no event log"));
    poll();
}

EventLogView::~EventLogView() = default;

void EventLogView::poll() {
    if (!cursor_.log() || cursor_.log()->lastSequence() == cursor_.afterSequence())
        return;
    QScrollBar* bar = table_->verticalScrollBar();
    const bool at_bottom = bar->value() >= bar->maximum();
    const std::vector<DeviceEvent> events = cursor_.poll();
    model_->add(events);
    if (at_bottom)
        table_->scrollToBottom();
    QString text = tr("%n event(s)", nullptr, model_->rowCount());
    if (cursor_.lost() > 0)
        text += tr("; %1 overwritten before they were shown").arg(cursor_.lost());
    status_->setText(text);
}

int EventLogView::rowCount() const {
    return model_->rowCount();
}

QString EventLogView::textOf(bool selected_only) const {
    QList<int> rows;
    if (selected_only && table_->selectionModel()) {
        for (const QModelIndex& i : table_->selectionModel()->selectedRows())
            rows.push_back(i.row());
        std::sort(rows.begin(), rows.end());
    }
    if (rows.isEmpty()) {
        for (int r = 0; r < model_->rowCount(); ++r)
            rows.push_back(r);
    }
    QString text;
    for (int c = 0; c < EventLogModel::ColumnCount; ++c)
        text += model_->headerData(c, Qt::Horizontal, Qt::DisplayRole).toString() +
                (c + 1 < EventLogModel::ColumnCount ? "\t" : "\n");
    for (int r : rows) {
        for (int c = 0; c < EventLogModel::ColumnCount; ++c)
            text += model_->text(model_->row(r), c) +
                    (c + 1 < EventLogModel::ColumnCount ? "\t" : "\n");
    }
    return text;
}

void EventLogView::copyToClipboard() {
    QApplication::clipboard()->setText(textOf(/*selected_only=*/true));
}

}  // namespace microsteer::ui
