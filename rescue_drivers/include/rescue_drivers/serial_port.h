// A serial port (RS-232, USB-ACM, or a pseudo-terminal of an emulator) in raw mode, and the pseudo-terminal a device
// emulator offers under a stable path (a symlink, like udev's /dev/ttyACM* names). POSIX termios; ROS-free.
#pragma once

#include <string>

namespace rescue_drivers {

// A byte stream to a device, as a protocol session sees it (a serial port; in tests, anything).
class ByteLink {
 public:
  virtual ~ByteLink() = default;
  // Waits up to timeout_ms for bytes; returns the count read (0 on timeout), -1 if the device is gone.
  virtual int read(char* buffer, int size, int timeout_ms, std::string* error) = 0;
  // Writes everything; false if the device is gone.
  virtual bool write(const std::string& data, std::string* error) = 0;
  // Drops whatever is waiting in the input buffer.
  virtual void flushInput() = 0;
};

class SerialPort : public ByteLink {
 public:
  SerialPort() = default;
  ~SerialPort() { close(); }
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  // Opens `path` raw, 8N1, at `baud` (ignored by USB-ACM and pseudo-terminals). False and *error on failure.
  bool open(const std::string& path, int baud, std::string* error);
  void close();
  bool isOpen() const { return fd_ >= 0; }
  // Waits up to timeout_ms for bytes; returns the count read (0 on timeout), -1 if the device is gone (closed).
  int read(char* buffer, int size, int timeout_ms, std::string* error) override;
  // Writes everything; false (and closes) if the device is gone.
  bool write(const std::string& data, std::string* error) override;
  // Drops whatever is waiting in the input buffer.
  void flushInput() override;

 private:
  int fd_ = -1;
};

// The master side of a pseudo-terminal whose slave is linked at `link_path` (replacing what is there). The device
// emulator reads commands from and writes replies to fd(); unplug() removes the link and closes the terminal, as a
// pulled USB cable does; plug() makes a new one.
class PseudoTerminal {
 public:
  explicit PseudoTerminal(const std::string& link_path) : link_(link_path) {}
  ~PseudoTerminal() { unplug(); }
  bool plug(std::string* error);
  void unplug();
  bool plugged() const { return master_ >= 0; }
  int fd() const { return master_; }
  int read(char* buffer, int size, int timeout_ms);  // 0 on timeout, -1 on error
  bool write(const std::string& data);
  const std::string& linkPath() const { return link_; }

 private:
  std::string link_;
  int master_ = -1;
};

}  // namespace rescue_drivers
