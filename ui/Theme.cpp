#include "Theme.h"

#include <QApplication>
#include <QPalette>
#include <QStyleFactory>

namespace microsteer::ui {

void applyInstrumentTheme(QApplication& app) {
    app.setStyle(QStyleFactory::create("Fusion"));
    QPalette p;
    const QColor window(30, 33, 38);
    const QColor base(22, 24, 28);
    const QColor text(222, 226, 230);
    const QColor accent(70, 160, 230);
    p.setColor(QPalette::Window, window);
    p.setColor(QPalette::WindowText, text);
    p.setColor(QPalette::Base, base);
    p.setColor(QPalette::AlternateBase, window);
    p.setColor(QPalette::ToolTipBase, QColor(45, 50, 58));
    p.setColor(QPalette::ToolTipText, text);
    p.setColor(QPalette::Text, text);
    p.setColor(QPalette::Button, QColor(42, 46, 53));
    p.setColor(QPalette::ButtonText, text);
    p.setColor(QPalette::BrightText, QColor(255, 80, 80));
    p.setColor(QPalette::Highlight, accent);
    p.setColor(QPalette::HighlightedText, Qt::black);
    p.setColor(QPalette::Link, accent);
    p.setColor(QPalette::PlaceholderText, QColor(120, 125, 135));
    p.setColor(QPalette::Disabled, QPalette::Text, QColor(110, 115, 122));
    p.setColor(QPalette::Disabled, QPalette::ButtonText, QColor(110, 115, 122));
    p.setColor(QPalette::Disabled, QPalette::WindowText, QColor(110, 115, 122));
    app.setPalette(p);
    app.setStyleSheet(
        "QPushButton#stopButton, QPushButton#bigStopButton {"
        "  background:#c0392b; color:white; font-weight:bold; border:1px solid #e74c3c;"
        "  border-radius:4px; padding:4px 14px; }"
        "QPushButton#bigStopButton { font-size:20px; letter-spacing:2px; }"
        "QPushButton#stopButton:pressed, QPushButton#bigStopButton:pressed { background:#922b21; }"
        "QLabel#badge { background:#d68910; color:#111; font-weight:bold; padding:3px 10px;"
        "  border-radius:3px; letter-spacing:1px; }"
        "QDockWidget::title { padding:4px 6px; background:#24272d; }"
        "QToolBar { spacing:6px; padding:3px; border:none; }"
        "QStatusBar QLabel { padding:0 8px; }");
}

}  // namespace microsteer::ui
