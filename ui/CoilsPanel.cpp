#include "CoilsPanel.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSettings>
#include <QSignalBlocker>
#include <QVBoxLayout>

#include <algorithm>

#include "CurrentBars.h"
#include "microsteer/coils/CurrentLimits.h"
#include "microsteer/coils/DeviceListing.h"

namespace microsteer::ui {
namespace {

constexpr const char* kGroup = "coilsPanel/";
const std::array<const char*, kCoilCount> kCoilNames{"+X", "−X", "+Y", "−Y", "+Z", "−Z"};

QString hex4(std::uint16_t v) {
    return QStringLiteral("%1").arg(v, 4, 16, QLatin1Char('0'));
}

}  // namespace

CoilsPanel::CoilsPanel(LoopPort& loop, QWidget* parent) : QWidget(parent), loop_(loop) {
    // Widgets are made in the order Tab visits them.
    auto* layout = new QVBoxLayout(this);
    auto* form = new QFormLayout;
    layout->addLayout(form);
    addAmplifierRows(form);
    addLimitRows(form);
    addConnectRow(layout);
    addCurrentsAndStop(layout);
    layout->addStretch(1);

    const QSettings q;
    serial_port_ = q.value(QString(kGroup) + "serialPort").toString();
    usb_device_ = q.value(QString(kGroup) + "usbDevice").toString();
    setSettings(loop_.settings().coils);

    connect(backend_, &QComboBox::currentIndexChanged, this, &CoilsPanel::onBackendChanged);
    connect(backend_, &QComboBox::activated, this, [this] {
        if (backend_->currentIndex() != static_cast<int>(CoilBackend::Simulated) && !scanned_)
            refreshDevices();
    });
    connect(refresh_, &QPushButton::clicked, this, &CoilsPanel::refreshDevices);
    connect(connect_, &QPushButton::clicked, this, &CoilsPanel::connectCoils);
}

// Which amplifier: backend, device (with Refresh) and wire protocol.
void CoilsPanel::addAmplifierRows(QFormLayout* form) {
    backend_ = new QComboBox(this);
    backend_->setObjectName("coilBackend");
    // In CoilBackend order: the index is the backend.
    backend_->addItem(tr("Simulated coils"));
    backend_->addItem(tr("Serial port (tty)"));
    backend_->addItem(tr("USB device"));
    backend_->setToolTip(tr("Which amplifier drives the coils; press Connect to switch"));
    form->addRow(tr("Backend"), backend_);

    device_ = new QComboBox(this);
    device_->setObjectName("coilDevice");
    device_->setEditable(true);
    device_->setInsertPolicy(QComboBox::NoInsert);
    device_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    device_->setMinimumContentsLength(12);
    refresh_ = new QPushButton(tr("Refresh"), this);
    refresh_->setObjectName("coilRefresh");
    refresh_->setToolTip(tr("List the serial ports and USB devices plugged in now"));
    auto* device_row = new QWidget(this);
    auto* device_layout = new QHBoxLayout(device_row);
    device_layout->setContentsMargins(0, 0, 0, 0);
    device_layout->addWidget(device_, 1);
    device_layout->addWidget(refresh_);
    form->addRow(tr("Device"), device_row);

    protocol_ = new QComboBox(this);
    protocol_->setObjectName("coilProtocol");
    protocol_->addItem(tr("v1 (115200 baud)"), QStringLiteral("v1"));
    protocol_->addItem(tr("Lab firmware main_new_arduino (SerialTransfer, 500000 baud)"),
                       QStringLiteral("serialtransfer"));
    protocol_->addItem(tr("Lab firmware main2 (SerialTransfer, 115200 baud, unconfirmed)"),
                       QStringLiteral("serialtransfer-main2"));
    protocol_->setToolTip(tr("The amplifier firmware's wire protocol (docs/protocol.md)"));
    form->addRow(tr("Protocol"), protocol_);
}

// The current limits each coil is held to, and the slew limit.
void CoilsPanel::addLimitRows(QFormLayout* form) {
    auto* limits = new QGridLayout;
    limits->setContentsMargins(0, 0, 0, 0);
    for (std::size_t i = 0; i < kCoilCount; ++i) {
        auto* box = new QDoubleSpinBox(this);
        box->setObjectName(QStringLiteral("coilLimit%1").arg(i));
        box->setRange(0.01, coils::CurrentLimits::kMaxAbsCap_A);  // the cap: docs/coils.md
        box->setSingleStep(0.1);
        box->setDecimals(2);
        box->setSuffix(tr(" A"));
        box->setToolTip(tr("Coil %1: the largest current ever commanded, either sign")
                            .arg(QString::fromUtf8(kCoilNames[i])));
        max_abs_A_[i] = box;
        const int r = static_cast<int>(i / 2);
        const int c = static_cast<int>(i % 2) * 2;
        auto* label = new QLabel(QString::fromUtf8(kCoilNames[i]), this);
        label->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
        limits->addWidget(label, r, c);
        limits->addWidget(box, r, c + 1);
    }
    limits->setColumnStretch(1, 1);
    limits->setColumnStretch(3, 1);
    form->addRow(tr("Limits"), limits);
    max_slew_A_per_s_ = new QDoubleSpinBox(this);
    max_slew_A_per_s_->setObjectName("coilSlew");
    max_slew_A_per_s_->setRange(0.1, 10000.0);
    max_slew_A_per_s_->setDecimals(1);
    max_slew_A_per_s_->setSuffix(tr(" A/s"));
    max_slew_A_per_s_->setToolTip(
        tr("Largest change of any coil's current per second (a STOP is always immediate)"));
    form->addRow(tr("Slew limit"), max_slew_A_per_s_);
}

// Connect, and what the coils are connected to and what the last scan found.
void CoilsPanel::addConnectRow(QVBoxLayout* layout) {
    connect_ = new QPushButton(tr("Connect"), this);
    connect_->setObjectName("coilConnect");
    connect_->setFocusPolicy(Qt::NoFocus);
    connect_->setToolTip(
        tr("Stop the loop (coils to zero), open this amplifier with these limits and run "
           "again"));
    layout->addWidget(connect_);
    connect_status_ = new QLabel(this);
    connect_status_->setObjectName("coilConnectStatus");
    connect_status_->setWordWrap(true);
    connect_status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(connect_status_);
    scan_status_ = new QLabel(this);
    scan_status_->setObjectName("coilScanStatus");
    scan_status_->setWordWrap(true);
    scan_status_->setStyleSheet("color:#9aa3ad");
    layout->addWidget(scan_status_);
}

// The coils' currents, the loop's word on them, and the big STOP.
void CoilsPanel::addCurrentsAndStop(QVBoxLayout* layout) {
    bars_ = new CurrentBars(this);
    status_ = new QLabel(this);
    status_->setWordWrap(true);
    // Until the first snapshot (none comes while the loop is stopped).
    status_->setText(tr("No loop running: coils not driven."));
    auto* big_stop = new QPushButton(tr("STOP"), this);
    big_stop->setObjectName("bigStopButton");
    big_stop->setMinimumHeight(56);
    big_stop->setFocusPolicy(Qt::NoFocus);
    big_stop->setToolTip(tr("Emergency stop: all coils to zero at once and disarm (Space)"));
    connect(big_stop, &QPushButton::clicked, this, &CoilsPanel::stopRequested);
    layout->addWidget(bars_);
    layout->addWidget(status_);
    layout->addWidget(big_stop);
}

CoilsPanel::~CoilsPanel() {
    saveValues();
}

CoilBackendChoice CoilsPanel::choice() const {
    CoilBackendChoice c;
    c.backend = static_cast<CoilBackend>(backend_->currentIndex());
    const QString typed = device_->currentText().trimmed();
    c.serial_port = (c.backend == CoilBackend::SerialPort ? typed : serial_port_).toStdString();
    c.usb_device = (c.backend == CoilBackend::Usb ? typed : usb_device_).toStdString();
    return c;
}

pipeline::CoilSettings CoilsPanel::settingsFrom(pipeline::CoilSettings s) const {
    s.spec = choice().toSpec();
    s.protocol = protocol_->currentData().toString().toStdString();
    for (std::size_t i = 0; i < kCoilCount; ++i)
        s.limits.max_abs_A[i] = max_abs_A_[i]->value();
    s.limits.max_slew_A_per_s = max_slew_A_per_s_->value();
    return s;
}

void CoilsPanel::setSettings(const pipeline::CoilSettings& s) {
    const CoilBackendChoice c = CoilBackendChoice::fromSpec(s.spec);
    if (c.backend == CoilBackend::SerialPort)
        serial_port_ = QString::fromStdString(c.serial_port);
    if (c.backend == CoilBackend::Usb)
        usb_device_ = QString::fromStdString(c.usb_device);
    {
        const QSignalBlocker block(backend_);
        backend_->setCurrentIndex(static_cast<int>(c.backend));
    }
    shown_backend_ = c.backend;
    fillDevices();
    const int protocol = protocol_->findData(QString::fromStdString(s.protocol));
    protocol_->setCurrentIndex(std::max(protocol, 0));
    for (std::size_t i = 0; i < kCoilCount; ++i)
        max_abs_A_[i]->setValue(s.limits.max_abs_A[i]);
    max_slew_A_per_s_->setValue(s.limits.max_slew_A_per_s);
    bars_->setLimit_A(*std::max_element(s.limits.max_abs_A.begin(), s.limits.max_abs_A.end()));
}

void CoilsPanel::onBackendChanged() {
    // Keep what was typed for the backend we leave.
    const QString typed = device_->currentText().trimmed();
    if (shown_backend_ == CoilBackend::SerialPort)
        serial_port_ = typed;
    if (shown_backend_ == CoilBackend::Usb)
        usb_device_ = typed;
    shown_backend_ = static_cast<CoilBackend>(backend_->currentIndex());
    fillDevices();
}

void CoilsPanel::fillDevices() {
    device_->clear();
    const bool real = shown_backend_ != CoilBackend::Simulated;
    device_->setEnabled(real);
    refresh_->setEnabled(real);
    protocol_->setEnabled(real);
    if (!real) {
        device_->lineEdit()->setPlaceholderText(tr("none (simulated)"));
        return;
    }
    const bool serial = shown_backend_ == CoilBackend::SerialPort;
    for (const auto& [text, tip] : serial ? ports_ : usb_) {
        device_->addItem(text);
        device_->setItemData(device_->count() - 1, tip, Qt::ToolTipRole);
    }
    device_->lineEdit()->setPlaceholderText(serial ? tr("/dev/ttyACM0") : tr("VID:PID[:serial]"));
    device_->setToolTip(serial ? tr("Serial port path of the amplifier")
                               : tr("USB CDC-ACM device as VID:PID or VID:PID:serial (hex)"));
    device_->setEditText(serial ? serial_port_ : usb_device_);
}

void CoilsPanel::refreshDevices() {
    ports_.clear();
    for (const coils::SerialPortInfo& p : coils::listSerialPorts())
        ports_.emplace_back(QString::fromStdString(p.path), QString::fromStdString(p.description));
    usb_.clear();
    const coils::UsbListing usb = coils::listUsbDevices();
    usb_note_ = QString::fromStdString(usb.message);
    int other_usb = 0;
    for (const coils::UsbDeviceInfo& d : usb.devices) {
        // Only CDC-ACM devices speak to us as a serial line; the others are counted.
        if (!d.cdc_acm) {
            ++other_usb;
            continue;
        }
        QString id = hex4(d.vendor_id) + ":" + hex4(d.product_id);
        if (!d.serial.empty())
            id += ":" + QString::fromStdString(d.serial);
        usb_.emplace_back(id, QString::fromStdString(d.manufacturer + " " + d.product));
    }
    scanned_ = true;
    // The current backend's text survives the refill.
    onBackendChanged();
    QString text = tr("%n serial port(s), ", nullptr, static_cast<int>(ports_.size())) +
                   tr("%n USB CDC-ACM device(s)", nullptr, static_cast<int>(usb_.size()));
    if (other_usb > 0)
        text += tr(" (%n other USB device(s))", nullptr, other_usb);
    if (!usb.bus_available)
        text += tr("; USB: %1").arg(usb_note_);
    scan_status_->setText(text + ".");
}

void CoilsPanel::connectCoils() {
    pipeline::PipelineSettings s = loop_.settings();
    s.coils = settingsFrom(s.coils);
    saveValues();
    bars_->setLimit_A(
        *std::max_element(s.coils.limits.max_abs_A.begin(), s.coils.limits.max_abs_A.end()));
    // Returns at once: the port's worker opens the amplifier; the window shows the progress and
    // what the device says (showConnection, the status line) from the port's state.
    loop_.restart(s);
}

void CoilsPanel::showConnection(const QString& text) {
    if (connect_status_->text() != text)
        connect_status_->setText(text);
}

void CoilsPanel::setBusy(bool busy) {
    connect_->setEnabled(!busy);
}

void CoilsPanel::saveValues() const {
    QSettings q;
    const CoilBackendChoice c = choice();
    q.setValue(QString(kGroup) + "serialPort", QString::fromStdString(c.serial_port));
    q.setValue(QString(kGroup) + "usbDevice", QString::fromStdString(c.usb_device));
}

}  // namespace microsteer::ui
