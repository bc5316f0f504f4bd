// Every window the console can open over its main window: each dialog, file chooser, message box,
// menu and context menu, and the other states the E-STOP must work from (a floating dock, a drag
// on the map). One list, here: a new dialog or menu joins it, and the E-STOP test
// (tests/gui/estop_everywhere_test.cpp) and benchmark open each entry in turn and check that Esc,
// Space and a click on the E-STOP each put ESTOP on the wire from there.
//
// None of them is modal: a modal window would keep the main window's E-STOP button from the
// mouse (Qt drops the events of a blocked window), so dialogs and choosers are windows of their
// own, and menus pop up without a nested event loop.
#pragma once

#include <functional>
#include <vector>

class QMenu;
class QPoint;
class QWidget;

namespace waymark::gui {

class MainWindow;

struct ConsoleWindow {
  const char* name;
  /// kWindow: a dialog, chooser or message box; kMenu: a menu or list that pops up (Esc closes it
  /// as it stops); kDock: a dock made floating; kDrag: the widget to press and drag on (the
  /// caller drags).
  enum class Kind { kWindow, kMenu, kDock, kDrag } kind;
  /// Opens it as the operator would (the menu bar, a button, a context menu) and returns the
  /// window that opened, without blocking; nullptr when this console has no such window (the
  /// "Take control" question on a console that is not remote).
  std::function<QWidget*(MainWindow&)> open;
};

/// The list, in the order the menus and panels show them.
const std::vector<ConsoleWindow>& consoleWindows();

/// Pops `menu` up at `global` without a nested event loop; it deletes itself when it closes.
QMenu* popupMenu(QMenu* menu, const QPoint& global);

/// Whether a key typed into `w` is text (a line edit, spin box, text edit, editable combo):
/// Space then types, it does not stop the robot.
bool takesText(const QWidget* w);

}  // namespace waymark::gui
