// waymark --measure S (measure.cpp).
#pragma once

namespace waymark::console {
class ConsoleController;
}

namespace waymark::gui {

class MainWindow;

/// After the first second (start-up, handshake, first layout, not the steady state), S seconds
/// of the window's own figures (frame rate, pipeline time and latency, the UI thread's stalls;
/// with `record`, the recording's) printed as one JSON line; then the window closes.
void scheduleMeasure(MainWindow& window, console::ConsoleController& controller, double seconds,
                     bool record);

}  // namespace waymark::gui
