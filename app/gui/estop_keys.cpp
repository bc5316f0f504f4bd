#include "gui/estop_keys.h"

#include <poll.h>

#include <future>

#include <X11/Xlib.h>
#include <X11/XKBlib.h>
#include <X11/extensions/XInput2.h>
#include <X11/keysym.h>

#include "common/stats.h"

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

void EstopKeyWatcher::loop(std::function<void(bool, std::string)> ready) {
  // The display is opened, used and closed on this thread only.
  Display* dpy = XOpenDisplay(nullptr);
  if (!dpy) return ready(false, "cannot open the X display");
  int opcode = 0, event = 0, error = 0, major = 2, minor = 0;
  if (!XQueryExtension(dpy, "XInputExtension", &opcode, &event, &error) ||
      XIQueryVersion(dpy, &major, &minor) != Success) {
    XCloseDisplay(dpy);
    return ready(false, "the X server has no XInput 2");
  }
  unsigned char bits[XIMaskLen(XI_LASTEVENT)] = {};
  XISetMask(bits, XI_RawKeyPress);
  XIEventMask mask{XIAllMasterDevices, static_cast<int>(sizeof bits), bits};
  // Raw events go to the root window, whichever window has the focus.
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
    if (cookie->type != GenericEvent || cookie->extension != opcode || !XGetEventData(dpy, cookie)) continue;
    if (cookie->evtype == XI_RawKeyPress) {
      const auto* raw = static_cast<const XIRawEvent*>(cookie->data);
      const unsigned key = static_cast<unsigned>(raw->detail);
      const bool repeat = raw->flags & XIKeyRepeat;
      if (!repeat && active_ && (key == escape || (key == space && !typing_))) {
        last_sent_ = steadySeconds();
        on_press_(key == space);
      }
    }
    XFreeEventData(dpy, cookie);
  }
  XCloseDisplay(dpy);
}

}  // namespace waymark::gui
