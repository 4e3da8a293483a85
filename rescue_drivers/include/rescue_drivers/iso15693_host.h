// The host side of the ISO 15693 RFID reader (framing rescue_drivers/iso15693.h, doc/rfid_protocol.md): polls the
// antenna field (inventory) at inventory_rate and serves memory reads and writes of the tags in reach, split into
// commands of at most 32 blocks; memory requests go before the next inventory. A command whose reply is silent or
// corrupt (CRC) is retried; a reply that arrives late is never taken for the next request's. A DeviceSession for
// SerialDeviceRunner: its service() runs one request or inventory at a time on the runner's thread; readMemory()
// and writeMemory() may be called from any thread and wait for theirs. ROS-free.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "rescue_drivers/iso15693.h"
#include "rescue_drivers/serial_device.h"

namespace rescue_drivers {
namespace iso15693 {

struct ReaderOptions {
  double inventory_rate = 10.0;  // Hz
  double reply_timeout = 0.2;    // s a command waits for its reply
  int retries = 2;               // more attempts after a silent or corrupt reply
  double service_timeout = 2.0;  // s a memory request waits for the reader
  int memory_bytes = 256;        // user memory per tag
  double data_timeout = 5.0;     // s without any answer before the reader counts as gone
};

struct ReaderStats {
  unsigned long inventories = 0, reads = 0, memory_reads = 0, memory_writes = 0, memory_failures = 0, retried = 0;
  ParserStats parser;
  std::string last_error;
};

class ReaderSession : public DeviceSession {
 public:
  // on_inventory: the UIDs in the field at host time `stamp` (s) (`now` gives it).
  ReaderSession(const ReaderOptions& options, std::function<void(const std::vector<Uid>&, double stamp)> on_inventory,
                std::function<double()> now);
  bool connect(ByteLink& link, std::string* error) override;
  void onBytes(const char*, int, double) override {}  // only replies to our requests count (read in service())
  bool service(ByteLink& link, std::string* error) override;
  int readTimeoutMs() const override { return 0; }
  Clock::time_point lastData() const override;
  double dataTimeout() const override { return o_.data_timeout; }
  void disconnected() override;

  // Memory of a tag in the field: bytes [offset, offset + length) (length 0: to the end). False and *message
  // ("reader not connected", "reader too slow", the tag's error) if it could not be done.
  bool readMemory(const std::string& uid_hex, int offset, int length, std::vector<uint8_t>* out, std::string* message);
  bool writeMemory(const std::string& uid_hex, int offset, const std::vector<uint8_t>& data, std::string* message);
  ReaderStats stats() const;
  const ReaderOptions& options() const { return o_; }

 private:
  using Job = std::function<bool(ByteLink&, std::string*, std::vector<uint8_t>*)>;
  bool transact(ByteLink& link, const std::vector<uint8_t>& request, Frame* reply, std::string* error);
  bool onWorker(Job job, std::string* message, std::vector<uint8_t>* data);

  ReaderOptions o_;
  std::function<void(const std::vector<Uid>&, double)> on_inventory_;
  std::function<double()> now_;
  StreamParser parser_;
  Clock::time_point next_inventory_, last_answer_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool connected_ = false;
  struct Pending {
    Job job;
    bool done = false, ok = false;
    std::string message;
    std::vector<uint8_t> data;
  };
  std::deque<std::shared_ptr<Pending>> jobs_;
  ReaderStats stats_;
};

}  // namespace iso15693
}  // namespace rescue_drivers
