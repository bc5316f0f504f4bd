// The window-wide banner: one strip across the whole window, under the menu bar and outside every
// dock, for the states an operator must never miss. Each state has its own segment, shown while
// its text is set: E-STOP LATCHED (with how to re-arm), LINK LOST, VIEW ONLY, REPLAY, and
// RECORDING (time, size, rate, drops and free disk). With none of them, a grey "no alarm"
// segment says so. The strip is always there, one line high: a state coming or going changes
// the strip only, never the window's layout (which would resize and redraw the map).
#pragma once

#include <array>

#include <QWidget>

class QLabel;

namespace waymark::gui {

class StateBanner : public QWidget {
  Q_OBJECT
 public:
  enum class State { kEstopLatched, kLinkLost, kViewOnly, kReplay, kRecording };
  static constexpr int kStates = 5;
  explicit StateBanner(QWidget* parent = nullptr);
  /// Shows `state`'s line with `text` (plain text); an empty text hides it.
  void set(State state, const QString& text);
  QString text(State state) const;
  bool shown(State state) const;

 private:
  void showCalm();
  std::array<QLabel*, kStates> lines_{};
  QLabel* calm_ = nullptr;
};

}  // namespace waymark::gui
