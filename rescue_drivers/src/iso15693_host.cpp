#include "rescue_drivers/iso15693_host.h"

#include <algorithm>
#include <memory>

namespace rescue_drivers {
namespace iso15693 {

ReaderSession::ReaderSession(const ReaderOptions& options,
                             std::function<void(const std::vector<Uid>&, double)> on_inventory,
                             std::function<double()> now)
    : o_(options), on_inventory_(std::move(on_inventory)), now_(std::move(now)) {
  if (!(o_.inventory_rate > 0)) o_.inventory_rate = 10.0;
}

ReaderStats ReaderSession::stats() const {
  std::lock_guard<std::mutex> l(mutex_);
  return stats_;
}

DeviceSession::Clock::time_point ReaderSession::lastData() const {
  std::lock_guard<std::mutex> l(mutex_);
  return last_answer_;
}

// One command, its reply; retried on silence or a corrupt reply. False if none came.
bool ReaderSession::transact(ByteLink& link, const std::vector<uint8_t>& request, Frame* reply, std::string* error) {
  for (int attempt = 0; attempt <= o_.retries; ++attempt) {
    // A late reply to an earlier (timed-out) request must not be taken for this one's.
    link.flushInput();
    parser_.clear();
    if (!link.write(std::string(request.begin(), request.end()), error)) return false;
    const auto until = Clock::now() + std::chrono::duration<double>(o_.reply_timeout);
    char buf[1024];
    while (Clock::now() < until) {
      const int n = link.read(buf, sizeof buf, 20, error);
      if (n < 0) return false;
      parser_.feed(reinterpret_cast<const uint8_t*>(buf), n);
      if (parser_.next(reply)) {
        std::lock_guard<std::mutex> l(mutex_);
        last_answer_ = Clock::now();
        stats_.parser = parser_.stats();
        return true;
      }
    }
    std::lock_guard<std::mutex> l(mutex_);
    ++stats_.retried;
    stats_.parser = parser_.stats();
  }
  *error = "no reply";
  return false;
}

bool ReaderSession::connect(ByteLink& link, std::string* error) {
  parser_.clear();
  Frame f;
  std::vector<Uid> uids;
  if (!transact(link, inventoryRequest(), &f, error) || !parseInventory(f, &uids, error)) return false;
  std::lock_guard<std::mutex> l(mutex_);
  connected_ = true;
  last_answer_ = Clock::now();
  next_inventory_ = Clock::now();
  return true;
}

void ReaderSession::disconnected() {
  // Requests that were waiting fail now, rather than at their timeout.
  std::lock_guard<std::mutex> l(mutex_);
  connected_ = false;
  for (auto& p : jobs_) {
    p->done = true;
    p->ok = false;
    p->message = "reader not connected";
  }
  jobs_.clear();
  cv_.notify_all();
}

bool ReaderSession::service(ByteLink& link, std::string* error) {
  // Memory jobs first (a DRFID write must not wait behind inventories), then the periodic inventory; waits at most
  // 50 ms so that the runner can stop.
  std::shared_ptr<Pending> job;
  {
    std::unique_lock<std::mutex> l(mutex_);
    const auto until = std::min(next_inventory_, Clock::now() + std::chrono::milliseconds(50));
    cv_.wait_until(l, until, [this] { return !jobs_.empty(); });
    if (!jobs_.empty()) {
      job = jobs_.front();
      jobs_.pop_front();
    }
  }
  if (job) {
    std::string m;
    std::vector<uint8_t> out;
    const bool ok = job->job(link, &m, &out);
    std::lock_guard<std::mutex> l(mutex_);
    job->ok = ok, job->message = m, job->data = std::move(out), job->done = true;
    cv_.notify_all();
    return true;  // a failed memory request is the tag's (out of reach), not the reader's
  }
  if (Clock::now() < next_inventory_) return true;
  next_inventory_ = Clock::now() +
                    std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o_.inventory_rate));
  Frame f;
  if (!transact(link, inventoryRequest(), &f, error)) return false;
  std::vector<Uid> uids;
  std::string err;
  if (!parseInventory(f, &uids, &err)) {
    std::lock_guard<std::mutex> l(mutex_);
    stats_.last_error = err;
    return true;
  }
  {
    std::lock_guard<std::mutex> l(mutex_);
    stats_.reads += uids.size();
    ++stats_.inventories;
  }
  on_inventory_(uids, now_());
  return true;
}

bool ReaderSession::onWorker(Job job, std::string* message, std::vector<uint8_t>* data) {
  auto p = std::make_shared<Pending>();
  p->job = std::move(job);
  std::unique_lock<std::mutex> l(mutex_);
  if (!connected_) {
    *message = "reader not connected: " + stats_.last_error;
    return false;
  }
  jobs_.push_back(p);
  cv_.notify_all();
  cv_.wait_for(l, std::chrono::duration<double>(o_.service_timeout), [&] { return p->done; });
  if (!p->done) {
    // Still queued or running: it finishes on the worker (it owns copies of what it needs), unseen.
    jobs_.erase(std::remove(jobs_.begin(), jobs_.end(), p), jobs_.end());
    *message = "reader too slow";
    ++stats_.memory_failures;
    return false;
  }
  *message = p->message;
  if (data) *data = p->data;
  return p->ok;
}

bool ReaderSession::readMemory(const std::string& uid_hex, int offset, int length, std::vector<uint8_t>* out,
                               std::string* message) {
  Uid uid;
  if (!uidFromHex(uid_hex, &uid) || offset % kBlockSize != 0 || offset < 0 || offset >= o_.memory_bytes || length < 0) {
    *message = "bad request (UID must be 16 hex digits, offset a multiple of 4 inside the memory)";
    return false;
  }
  const int len = length == 0 ? o_.memory_bytes - offset : std::min(length, o_.memory_bytes - offset);
  std::vector<uint8_t> data;
  const bool ok = onWorker(
      [this, uid, offset, len](ByteLink& link, std::string* m, std::vector<uint8_t>* o) {
        for (int at = offset; at < offset + len;) {
          const int blocks = std::min(kMaxBlocksPerCommand, (offset + len - at + kBlockSize - 1) / kBlockSize);
          Frame f;
          std::vector<uint8_t> part;
          if (!transact(link, readBlocksRequest(uid, at / kBlockSize, blocks), &f, m)) return false;
          if (!parseReadBlocks(f, blocks, &part, m)) return false;
          o->insert(o->end(), part.begin(), part.end());
          at += blocks * kBlockSize;
        }
        return true;
      },
      message, &data);
  std::lock_guard<std::mutex> l(mutex_);
  if (ok) {
    data.resize(len);
    *out = data;
    ++stats_.memory_reads;
  } else if (message->rfind("reader too slow", 0) != 0) {
    ++stats_.memory_failures;
  }
  return ok;
}

bool ReaderSession::writeMemory(const std::string& uid_hex, int offset, const std::vector<uint8_t>& bytes,
                                std::string* message) {
  Uid uid;
  if (!uidFromHex(uid_hex, &uid) || offset % kBlockSize != 0 || offset < 0 ||
      offset + bytes.size() > static_cast<size_t>(o_.memory_bytes)) {
    *message = "bad request (UID, offset or length outside the tag's memory)";
    return false;
  }
  const bool ok = onWorker(
      [this, uid, offset, bytes](ByteLink& link, std::string* m, std::vector<uint8_t>*) {
        for (size_t at = 0; at < bytes.size();) {
          const size_t n = std::min<size_t>(bytes.size() - at, kMaxBlocksPerCommand * kBlockSize);
          Frame f;
          if (!transact(link,
                        writeBlocksRequest(uid, (offset + at) / kBlockSize,
                                           std::vector<uint8_t>(bytes.begin() + at, bytes.begin() + at + n)),
                        &f, m))
            return false;
          if (!parseWriteBlocks(f, m)) return false;
          at += n;
        }
        return true;
      },
      message, nullptr);
  std::lock_guard<std::mutex> l(mutex_);
  if (ok)
    ++stats_.memory_writes;
  else if (message->rfind("reader too slow", 0) != 0)
    ++stats_.memory_failures;
  return ok;
}

}  // namespace iso15693
}  // namespace rescue_drivers
