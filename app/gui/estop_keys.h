// The E-STOP keys and the E-STOP button, read straight from the X server on a thread of their
// own. Qt delivers key and mouse events on the window's thread, after whatever it is doing (a
// software-GL map render, a large overlay): a press waits behind it. This watcher opens its own
// X connection and listens to the XInput2 raw key and button events of every device. When Escape
// (or Space while no text field has the focus) goes down while a window of the console (the main
// window, a dialog, a chooser, a menu) is the active one, or the left button goes down with the
// pointer on the E-STOP button of the main window
// (and no other window over it), it calls the E-STOP at once from its thread. The window's own
// handling stays as the second path (and the only one on other platforms); it leaves out a press
// the watcher has just sent.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>

namespace waymark::gui {

class EstopKeyWatcher {
 public:
  enum class Source { kEscape, kSpace, kButton };
  /// `on_press(source)` runs on the watcher's thread.
  explicit EstopKeyWatcher(std::function<void(Source)> on_press) : on_press_(std::move(on_press)) {}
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
  /// The console's top-level X window and its E-STOP button's rectangle in that window's
  /// coordinates (device pixels); a width of 0: no button.
  void setButton(unsigned long window, int x, int y, int w, int h);
  /// Whether the watcher sent the E-STOP for the key press (button press) the X server stamped
  /// `x_time` (ms, the server's clock that Qt's events carry as their timestamp).
  bool sentForKey(unsigned long x_time) const { return near(last_key_time_, x_time); }
  bool sentForButton(unsigned long x_time) const { return near(last_button_time_, x_time); }
  /// Whether the key with this X keycode is held down now, as the raw events of the devices tell
  /// (X auto-repeat's release-and-press pairs are not among them: a held key stays down).
  bool keyDown(unsigned keycode) const {
    return keycode < keys_down_.size() && keys_down_[keycode];
  }

 private:
  void loop(std::function<void(bool ok, std::string why)> ready);
  bool pointerOnButton(void* display) const;
  std::function<void(Source)> on_press_;
  std::thread thread_;
  std::atomic<bool> running_{false}, stop_{false};
  std::atomic<bool> active_{false}, typing_{false};
  static bool near(const std::atomic<unsigned long>& sent, unsigned long t) {
    const unsigned long s = sent;
    return s != 0 && (s > t ? s - t : t - s) <= 2;
  }
  std::atomic<unsigned long> last_key_time_{0}, last_button_time_{0};  // X server ms
  std::atomic<unsigned long> window_{0};
  std::atomic<uint64_t> button_{0};                 // x, y, w, h: 16 bits each
  std::array<std::atomic<bool>, 256> keys_down_{};  // by X keycode
};

/// Why no X display can be opened here (DISPLAY unset, or the server does not answer); "" when
/// one can.
std::string xDisplayProblem();

}  // namespace waymark::gui
