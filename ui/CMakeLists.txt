# The Qt Widgets desktop app. The only place (with tests/gui) that links Qt.
# (filled by the desktop app work)
