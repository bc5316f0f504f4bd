#include "gui/estop_keys.h"

#include <poll.h>

#include <algorithm>
#include <cstdlib>
#include <future>

#include <X11/XKBlib.h>
#include <X11/Xlib.h>
#include <X11/extensions/XInput2.h>
#include <X11/keysym.h>

namespace waymark::gui {

bool EstopKeyWatcher::start(std::string* why) {
  if (running_) return true;
  stop_ = false;
  std::promise<std::pair<bool, std::string>> ready;
  auto answer = ready.get_future();
  thread_ = std::thread([this, &ready] {
    loop([&ready](bool ok, std::string reason) { ready.set_value({ok, std::move(reason)}); });
  });
  const auto [ok, reason] = answer.get();
  if (!ok) {
    thread_.join();
    if (why) *why = reason;
    return false;
  }
  running_ = true;
  return true;
}

void EstopKeyWatcher::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  running_ = false;
}

void EstopKeyWatcher::setButton(unsigned long window, int x, int y, int w, int h) {
  auto u16 = [](int v) { return static_cast<uint64_t>(std::clamp(v, 0, 0xFFFF)); };
  button_ = u16(x) | u16(y) << 16 | u16(w) << 32 | u16(h) << 48;
  window_ = window;
}

bool EstopKeyWatcher::pointerOnButton(void* display) const {
  auto* dpy = static_cast<Display*>(display);
  const Window target = window_;
  const uint64_t b = button_;
  const int bx = b & 0xFFFF, by = (b >> 16) & 0xFFFF, bw = (b >> 32) & 0xFFFF,
            bh = (b >> 48) & 0xFFFF;
  if (!target || bw == 0) return false;
  // Down the window tree under the pointer from the root: the pointer is on the console only
  // when its window is on that path (no other window covers the button).
  Window w = DefaultRootWindow(dpy);
  for (int depth = 0; depth < 16 && w != None; ++depth) {
    Window root = None, child = None;
    int rx = 0, ry = 0, wx = 0, wy = 0;
    unsigned mask = 0;
    if (!XQueryPointer(dpy, w, &root, &child, &rx, &ry, &wx, &wy, &mask)) return false;
    if (w == target) return wx >= bx && wx < bx + bw && wy >= by && wy < by + bh;
    w = child;
  }
  return false;
}

void EstopKeyWatcher::loop(std::function<void(bool, std::string)> ready) {
  // The display is opened, used and closed on this thread only.
  Display* dpy = XOpenDisplay(nullptr);
  if (!dpy) return ready(false, "cannot open the X display");
  // 2.2: raw events arrive while another client (or a menu of ours) grabs the keyboard or pointer.
  int opcode = 0, event = 0, error = 0, major = 2, minor = 2;
  if (!XQueryExtension(dpy, "XInputExtension", &opcode, &event, &error) ||
      XIQueryVersion(dpy, &major, &minor) != Success) {
    XCloseDisplay(dpy);
    return ready(false, "the X server has no XInput 2");
  }
  unsigned char bits[XIMaskLen(XI_LASTEVENT)] = {};
  XISetMask(bits, XI_RawKeyPress);
  XISetMask(bits, XI_RawKeyRelease);
  XISetMask(bits, XI_RawButtonPress);
  XIEventMask mask{XIAllMasterDevices, static_cast<int>(sizeof bits), bits};
  // Raw events go to the root window, whichever window has the focus or the pointer.
  XISelectEvents(dpy, DefaultRootWindow(dpy), &mask, 1);
  XSync(dpy, False);
  const unsigned escape = XKeysymToKeycode(dpy, XK_Escape), space = XKeysymToKeycode(dpy, XK_space);
  ready(true, {});
  pollfd pfd{ConnectionNumber(dpy), POLLIN, 0};
  while (!stop_) {
    if (!XPending(dpy)) {
      poll(&pfd, 1, 100);
      continue;
    }
    XEvent ev;
    XNextEvent(dpy, &ev);
    XGenericEventCookie* cookie = &ev.xcookie;
    if (cookie->type != GenericEvent || cookie->extension != opcode || !XGetEventData(dpy, cookie))
      continue;
    if (cookie->evtype == XI_RawKeyPress) {
      const auto* raw = static_cast<const XIRawEvent*>(cookie->data);
      const unsigned key = static_cast<unsigned>(raw->detail);
      const bool repeat = raw->flags & XIKeyRepeat;
      if (key < keys_down_.size()) keys_down_[key] = true;
      if (!repeat && active_ && (key == escape || (key == space && !typing_))) {
        last_key_time_ = raw->time;  // first: the window's path then leaves this press out
        on_press_(key == space ? Source::kSpace : Source::kEscape);
      }
    } else if (cookie->evtype == XI_RawKeyRelease) {
      const auto* raw = static_cast<const XIRawEvent*>(cookie->data);
      if (static_cast<unsigned>(raw->detail) < keys_down_.size())
        keys_down_[static_cast<unsigned>(raw->detail)] = false;
    } else if (cookie->evtype == XI_RawButtonPress) {
      const auto* raw = static_cast<const XIRawEvent*>(cookie->data);
      if (raw->detail == 1 && active_ && pointerOnButton(dpy)) {
        last_button_time_ = raw->time;
        on_press_(Source::kButton);
      }
    }
    XFreeEventData(dpy, cookie);
  }
  XCloseDisplay(dpy);
}

std::string xDisplayProblem() {
  const char* name = std::getenv("DISPLAY");
  if (!name || !*name) return "no display: DISPLAY is not set";
  Display* dpy = XOpenDisplay(nullptr);
  if (!dpy) return std::string("cannot open the X display ") + name;
  XCloseDisplay(dpy);
  return {};
}

}  // namespace waymark::gui
