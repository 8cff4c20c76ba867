// Journal frames, their scan, and the writer thread that groups records into one write and one
// sync so that the tick thread never waits on the disk.
#include "server/journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include <boost/crc.hpp>

#include "server/log.hpp"

namespace drm1::server {

namespace {

constexpr std::size_t kFrameHeaderBytes = 8;
// A record is a command or a load's scenario text; anything longer is a length gone wrong.
constexpr std::uint32_t kMaxRecordBytes = 64u << 20;

std::uint32_t crc32(std::string_view bytes) {
  boost::crc_32_type crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}

std::uint32_t get_u32(std::string_view bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i)
    v |= static_cast<std::uint32_t>(
             static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(i)]))
         << (8 * i);
  return v;
}

bool only_zeros(std::string_view bytes) {
  return std::all_of(bytes.begin(), bytes.end(), [](char c) { return c == '\0'; });
}

}  // namespace

std::optional<JournalSync> parse_journal_sync(std::string_view text) {
  if (text == "always") return JournalSync::Always;
  if (text == "everysec") return JournalSync::EverySec;
  if (text == "no") return JournalSync::No;
  return std::nullopt;
}

const char* to_string(JournalSync sync) {
  switch (sync) {
    case JournalSync::Always:
      return "always";
    case JournalSync::EverySec:
      return "everysec";
    case JournalSync::No:
      return "no";
  }
  return "?";
}

std::string frame_record(std::string_view payload) {
  std::string out;
  out.reserve(kFrameHeaderBytes + payload.size());
  put_u32(out, static_cast<std::uint32_t>(payload.size()));
  put_u32(out, crc32(payload));
  out.append(payload);
  return out;
}

JournalScan scan_journal(std::string_view bytes, const std::string& file_name) {
  JournalScan scan;
  std::size_t at = 0;
  while (at < bytes.size()) {
    const std::size_t index = scan.records.size();
    const std::string_view rest = bytes.substr(at);
    const auto torn = [&] {
      scan.torn_bytes = rest.size();
      return scan;
    };
    if (rest.size() < kFrameHeaderBytes) return torn();
    const std::uint32_t length = get_u32(bytes, at);
    const std::uint32_t checksum = get_u32(bytes, at + 4);
    const bool whole = length <= rest.size() - kFrameHeaderBytes;
    const std::string_view payload =
        whole ? rest.substr(kFrameHeaderBytes, length) : std::string_view{};
    const bool sound =
        length > 0 && length <= kMaxRecordBytes && whole && crc32(payload) == checksum;
    if (!sound) {
      // Cut short by the end of the file, or ending it with only zeros behind (a file the
      // filesystem extended before the data reached it): a write that never finished.
      const bool at_end = (length <= kMaxRecordBytes && !whole) ||
                          (whole && only_zeros(rest.substr(kFrameHeaderBytes + length))) ||
                          only_zeros(rest);
      if (at_end) return torn();
      throw JournalError(
          "journal " + file_name + ": record " + std::to_string(index) + " at byte " +
          std::to_string(at) + " is corrupt (" +
          (length == 0 || length > kMaxRecordBytes ? "impossible length "
                                                   : "checksum mismatch, length ") +
          std::to_string(length) + ") and " +
          std::to_string(rest.size() -
                         std::min<std::size_t>(rest.size(), kFrameHeaderBytes + length)) +
          " bytes follow it: refusing to replay past it");
    }
    try {
      scan.records.push_back(nlohmann::json::parse(payload));
    } catch (const nlohmann::json::parse_error&) {
      throw JournalError("journal " + file_name + ": record " + std::to_string(index) +
                         " at byte " + std::to_string(at) + " passes its checksum but is not JSON");
    }
    at += kFrameHeaderBytes + length;
    scan.valid_bytes = at;
  }
  return scan;
}

JournalScan read_journal(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read journal " + file.string());
  std::ostringstream s;
  s << in.rdbuf();
  return scan_journal(s.str(), file.string());
}

// ---- JournalWriter -------------------------------------------------------------------------

JournalWriter::JournalWriter(const std::filesystem::path& file, JournalSync sync,
                             std::uint64_t keep_bytes)
    : file_(file), sync_(sync) {
  fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error("cannot open journal " + file.string() + ": " + std::strerror(errno));
  if (::ftruncate(fd_, static_cast<off_t>(keep_bytes)) != 0 || ::lseek(fd_, 0, SEEK_END) < 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    throw std::runtime_error("cannot prepare journal " + file.string() + ": " + why);
  }
  writer_ = std::thread([this] { writer_loop(); });
}

JournalWriter::~JournalWriter() {
  close();
}

void JournalWriter::append(std::string_view payload, std::function<void()> on_durable) {
  bool was_empty = false;
  {
    std::lock_guard lock(mutex_);
    was_empty = pending_.empty();
    pending_ += frame_record(payload);
    if (on_durable) pending_callbacks_.push_back(std::move(on_durable));
  }
  // The writer waits for a first record; the ones after it, in the same turn, need no wake-up.
  if (was_empty) cv_.notify_one();
}

void JournalWriter::close() {
  {
    std::lock_guard lock(mutex_);
    if (stop_ && !writer_.joinable()) return;
    stop_ = true;
  }
  cv_.notify_one();
  if (writer_.joinable()) writer_.join();
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool JournalWriter::write_all(const std::string& bytes) {
  const off_t start = ::lseek(fd_, 0, SEEK_END);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      log(LogLevel::Error, "journal ", file_.string(), ": write failed: ", std::strerror(errno));
      // A half-written group would read back as a corrupt record once the retry lands after it.
      if (start >= 0 && ::ftruncate(fd_, start) != 0)
        log(LogLevel::Error, "journal ", file_.string(), ": cannot cut the failed write off");
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

void JournalWriter::writer_loop() {
  using Clock = std::chrono::steady_clock;
  auto last_sync = Clock::now();
  bool unsynced = false;
  const auto sync_now = [&] {
    if (::fdatasync(fd_) != 0)
      log(LogLevel::Error, "journal ", file_.string(),
          ": fdatasync failed: ", std::strerror(errno));
    last_sync = Clock::now();
    unsynced = false;
  };
  std::unique_lock lock(mutex_);
  for (;;) {
    const auto ready = [this] { return stop_ || !pending_.empty(); };
    if (sync_ == JournalSync::EverySec && unsynced)
      cv_.wait_until(lock, last_sync + std::chrono::seconds(1), ready);
    else
      cv_.wait(lock, ready);
    std::string bytes;
    bytes.swap(pending_);
    std::vector<std::function<void()>> callbacks;
    callbacks.swap(pending_callbacks_);
    const bool stopping = stop_;
    lock.unlock();
    bool written = true;
    if (!bytes.empty()) {
      written = write_all(bytes);
      if (written) unsynced = true;
    }
    if (written && unsynced &&
        (sync_ == JournalSync::Always ||
         (sync_ == JournalSync::EverySec &&
          (stopping || Clock::now() - last_sync >= std::chrono::seconds(1)))))
      sync_now();
    if (written) {
      for (auto& f : callbacks) f();
    }
    lock.lock();
    if (!written) {
      // Keep order: what failed goes back in front of what came meanwhile, and its
      // acknowledgements wait with it. Try again in a second.
      pending_.insert(0, bytes);
      pending_callbacks_.insert(pending_callbacks_.begin(),
                                std::make_move_iterator(callbacks.begin()),
                                std::make_move_iterator(callbacks.end()));
      if (stopping) {
        log(LogLevel::Error, "journal ", file_.string(), ": ", pending_.size(),
            " bytes could not be written before the stop");
        return;
      }
      cv_.wait_for(lock, std::chrono::seconds(1), [this] { return stop_; });
      continue;
    }
    if (stopping && pending_.empty()) return;
  }
}

}  // namespace drm1::server
