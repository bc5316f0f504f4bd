#include "gui/console_windows.h"

#include <QAbstractSpinBox>
#include <QApplication>
#include <QComboBox>
#include <QContextMenuEvent>
#include <QDockWidget>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QTextEdit>
#include <QToolBar>
#include <QToolButton>

#include "gui/main_window.h"
#include "map_view.h"

namespace waymark::gui {

namespace {

/// The newest visible top-level window with this object name (choosers and dialogs are
/// created when they open).
QWidget* topLevel(const char* name) {
  QWidget* found = nullptr;
  for (QWidget* w : QApplication::topLevelWidgets())
    if (w->objectName() == name && w->isVisible()) found = w;
  return found;
}

QWidget* menuBarMenu(MainWindow& w, const char* name) {
  auto* m = w.findChild<QMenu*>(name);
  if (!m) return nullptr;
  w.consoleMenuBar()->setActiveAction(m->menuAction());  // as a click on its title opens it
  return m;
}

QWidget* click(MainWindow& w, const char* button, const char* opens) {
  auto* b = w.findChild<QAbstractButton*>(button);
  if (!b) return nullptr;
  b->click();
  return topLevel(opens);
}

/// A context menu asked for as a right click asks: the event goes to `at`'s widget.
QWidget* contextMenu(QWidget* on) {
  if (!on) return nullptr;
  const QPoint local = on->rect().center();
  QContextMenuEvent ev(QContextMenuEvent::Mouse, local, on->mapToGlobal(local));
  QApplication::sendEvent(on, &ev);
  return QApplication::activePopupWidget();
}

}  // namespace

QMenu* popupMenu(QMenu* menu, const QPoint& global) {
  if (!menu) return nullptr;
  menu->setAttribute(Qt::WA_DeleteOnClose);
  menu->popup(global);
  return menu;
}

bool takesText(const QWidget* w) {
  return qobject_cast<const QLineEdit*>(w) || qobject_cast<const QAbstractSpinBox*>(w) ||
         qobject_cast<const QPlainTextEdit*>(w) || qobject_cast<const QTextEdit*>(w) ||
         (qobject_cast<const QComboBox*>(w) && static_cast<const QComboBox*>(w)->isEditable());
}

const std::vector<ConsoleWindow>& consoleWindows() {
  using K = ConsoleWindow::Kind;
  static const std::vector<ConsoleWindow> list = {
      {"File menu", K::kMenu, [](MainWindow& w) { return menuBarMenu(w, "menu_file"); }},
      {"View menu", K::kMenu, [](MainWindow& w) { return menuBarMenu(w, "menu_view"); }},
      {"Help menu", K::kMenu, [](MainWindow& w) { return menuBarMenu(w, "menu_help"); }},
      {"Help > Keys", K::kWindow,
       [](MainWindow& w) -> QWidget* {
         auto* a = w.findChild<QAction*>("action_keys");
         if (!a) return nullptr;
         a->trigger();
         return topLevel("dialog_keys");
       }},
      {"Overlays menu", K::kMenu,
       [](MainWindow& w) -> QWidget* {
         // Qt's tool button opens it with a nested loop; popped up here where it opens.
         auto* b = w.findChild<QToolButton*>("overlays");
         if (!b || !b->menu()) return nullptr;
         b->menu()->popup(b->mapToGlobal(QPoint(0, b->height())));
         return b->menu();
       }},
      {"Camera list", K::kMenu,
       [](MainWindow& w) -> QWidget* {
         auto* combo = w.findChild<QComboBox*>("camera_combo");
         if (!combo) return nullptr;
         combo->showPopup();
         return QApplication::activePopupWidget();
       }},
      {"Tool bar and dock menu", K::kMenu,
       [](MainWindow& w) { return contextMenu(w.findChild<QToolBar*>("robot_toolbar")); }},
      {"Log context menu", K::kMenu,
       [](MainWindow& w) { return contextMenu(w.findChild<QPlainTextEdit*>("log")); }},
      {"Text field context menu", K::kMenu,
       [](MainWindow& w) -> QWidget* {
         // A text field's own menu (the Connection panel's laser port; Qt opens it with a nested
         // loop; popped up here without one).
         auto* field = w.findChild<QLineEdit*>("laser_port");
         return field ? popupMenu(field->createStandardContextMenu(),
                                  field->mapToGlobal(field->rect().center()))
                      : nullptr;
       }},
      {"Tuning > Load profile chooser", K::kWindow,
       [](MainWindow& w) { return click(w, "tuning_load", "chooser_load_profile"); }},
      {"Tuning > Save profile chooser", K::kWindow,
       [](MainWindow& w) { return click(w, "tuning_save", "chooser_save_profile"); }},
      {"Mission tuning > Load profile chooser", K::kWindow,
       [](MainWindow& w) {
         return click(w, "mission_tuning_load", "chooser_load_mission_profile");
       }},
      {"Mission tuning > Save profile chooser", K::kWindow,
       [](MainWindow& w) {
         return click(w, "mission_tuning_save", "chooser_save_mission_profile");
       }},
      {"Localization tuning > Load profile chooser", K::kWindow,
       [](MainWindow& w) { return click(w, "locnav_tuning_load", "chooser_load_locnav_profile"); }},
      {"Localization tuning > Save profile chooser", K::kWindow,
       [](MainWindow& w) { return click(w, "locnav_tuning_save", "chooser_save_locnav_profile"); }},
      {"Calibration > Save YAML chooser", K::kWindow,
       [](MainWindow& w) { return click(w, "calibration_save", "chooser_save_calibration"); }},
      {"Survey > Save chooser", K::kWindow,
       [](MainWindow& w) { return click(w, "survey_save", "chooser_save_survey"); }},
      {"3D map window", K::kWindow, [](MainWindow& w) { return w.openOrbitMap(); }},
      {"Cameras dialog", K::kWindow, [](MainWindow& w) { return w.openCamerasDialog(); }},
      {"Cameras > camera_info chooser", K::kWindow,
       [](MainWindow& w) -> QWidget* {
         QWidget* d = w.openCamerasDialog();
         auto* b = d ? d->findChild<QAbstractButton*>("camera_info_browse") : nullptr;
         if (!b) return nullptr;
         b->click();
         return topLevel("chooser_camera_info");
       }},
      {"Take control question", K::kWindow,
       [](MainWindow& w) { return w.askTakeControl(QStringLiteral("console 127.0.0.1:1")); }},
      {"Floating dock", K::kDock,
       [](MainWindow& w) -> QWidget* {
         auto* d = w.findChild<QDockWidget*>("tuning");
         if (!d) return nullptr;
         d->setFloating(true);
         d->show();
         d->raise();
         return d;
       }},
      {"Drag on the map", K::kDrag, [](MainWindow& w) -> QWidget* { return w.mapView(); }},
  };
  return list;
}

}  // namespace waymark::gui
