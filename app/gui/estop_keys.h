// The E-STOP keys, read straight from the X server on a thread of their own. Qt delivers key
// events on the window's thread, after whatever it is doing (a software-GL map render, a large
// overlay): a press waits behind it. This watcher opens its own X connection, listens to the
// XInput2 raw key events of every keyboard, and when Escape (or Space while no text field has
// the focus) goes down while the console's window is the active one, it calls the E-STOP at once
// from its thread. The window's own key handling stays as the second path (and the only one on
// other platforms); it leaves out a press the watcher has just sent.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <thread>

namespace waymark::gui {

class EstopKeyWatcher {
 public:
  /// `on_press(space)` runs on the watcher's thread.
  explicit EstopKeyWatcher(std::function<void(bool space)> on_press) : on_press_(std::move(on_press)) {}
  ~EstopKeyWatcher() { stop(); }
  /// Opens the X display (DISPLAY) and starts listening; false with the reason when it cannot
  /// (no X server, no XInput 2).
  bool start(std::string* why);
  void stop();
  bool running() const { return running_; }
  /// Kept current by the window: whether it is the active window, and whether the focus is in a
  /// field that takes text (Space then types, it does not stop the robot).
  void setActive(bool active) { active_ = active; }
  void setTyping(bool typing) { typing_ = typing; }
  /// Steady seconds of the last E-STOP the watcher sent (−1: none).
  double lastSent() const { return last_sent_; }

 private:
  void loop(std::function<void(bool ok, std::string why)> ready);
  std::function<void(bool)> on_press_;
  std::thread thread_;
  std::atomic<bool> running_{false}, stop_{false};
  std::atomic<bool> active_{false}, typing_{false};
  std::atomic<double> last_sent_{-1};
};

}  // namespace waymark::gui
