// Bytes-only links: the one interface every transport implements (serial via libserialport,
// pseudo-terminals via termios, TCP, in-memory loopback). No protocol knowledge here.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/status.h"

namespace waymark::dev {

class ByteStream {
 public:
  virtual ~ByteStream() = default;
  /// Writes all bytes or fails (kIoError; the link is then closed).
  virtual Status write(const uint8_t* data, size_t n) = 0;
  Status write(const std::vector<uint8_t>& b) { return write(b.data(), b.size()); }
  /// Reads what is available, waiting at most timeout_ms for the first byte. Returns the number
  /// of bytes read (0 on timeout) or −1 when the link is closed or failed (see lastError()).
  virtual int read(uint8_t* buf, size_t max, int timeout_ms) = 0;
  virtual bool isOpen() const = 0;
  virtual void close() = 0;
  /// A human description, e.g. "/dev/ttyUSB0 @ 9600" or "tcp 127.0.0.1:8101".
  virtual std::string describe() const = 0;
  /// Serial only: change the baud rate (the ARCOS handshake retries at other rates).
  virtual Status setBaud(int /*baud*/) { return {StatusCode::kUnsupported, "no baud rate"}; }
  /// Time one byte takes on the wire (10 bits at the baud rate) for a real serial line; 0 for
  /// links without a physical rate (pseudo-terminals, TCP, in-memory). Framers use it to tell a
  /// packet still arriving from one that never will.
  virtual double secondsPerByte() const { return 0; }
  const Status& lastError() const { return last_error_; }

 protected:
  Status last_error_;
};

struct SerialSettings {
  int baud = 9600;
  bool rts_cts = false;  // hardware flow control; 8N1 always
};

/// A port the GUI can offer: path and a description from the system.
struct PortInfo {
  std::string path;
  std::string description;
};

/// Serial ports libserialport sees (USB adapters, on-board UARTs). Pseudo-terminals are not
/// listed: libserialport 0.1.1 does not know them.
std::vector<PortInfo> listSerialPorts();

/// Opens a link by its name: "tcp:HOST:PORT" → TCP client; a pseudo-terminal (/dev/pts/N, or a
/// symlink to one) → the termios backend (libserialport refuses ptys); anything else → the
/// serial port through libserialport.
Status openTransport(const std::string& name, const SerialSettings& settings,
                     std::unique_ptr<ByteStream>& out);

std::unique_ptr<ByteStream> openSerialPort(const std::string& path, const SerialSettings& s,
                                           Status& status);
std::unique_ptr<ByteStream> openPtyDevice(const std::string& path, int baud, Status& status);
std::unique_ptr<ByteStream> connectTcp(const std::string& host, int port, Status& status,
                                       int timeout_ms = 2000);

/// True when `path` (after following links) is a pseudo-terminal slave.
bool isPseudoTerminal(const std::string& path);

}  // namespace waymark::dev
