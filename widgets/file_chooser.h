// A file chooser that does not block the console: it is a window of its own, not modal, so the
// window behind it (its E-STOP button, its keys, its panels) stays live while the operator picks a
// file. What was chosen arrives through `chosen`; cancelling calls nothing.
#pragma once

#include <functional>

#include <QString>

class QFileDialog;
class QWidget;

namespace waymark::widgets {

struct FileChooserSpec {
  QString object_name;  // how tests and the console's list of windows find it ("chooser_…")
  QString title;
  QString start;      // the file or folder it opens at
  QString filter;     // "YAML (*.yaml *.yml)"
  bool save = false;  // false: an existing file to open
};

/// Opens the chooser (Qt's own dialog, never a native one: a native chooser is another
/// program's window, outside the console's E-STOP keys) and returns it; it deletes itself when
/// closed.
QFileDialog* openFileChooser(QWidget* parent, const FileChooserSpec& spec,
                             std::function<void(const QString&)> chosen);

}  // namespace waymark::widgets
