// A mission's command journal: framed records (length + CRC32 + JSON text) appended by one
// writer thread, made durable as `--journal-sync` asks, and read back with a torn last record
// told apart from a corrupt one. What the records mean is the mission's (mission_journal.cpp).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace drm1::server {

/// When an appended record is forced to disk: with every group of records before their
/// acknowledgements go out (always), at most a second later (everysec), or when the OS likes (no).
enum class JournalSync { Always, EverySec, No };
/// "always", "everysec", "no"; nullopt for anything else.
std::optional<JournalSync> parse_journal_sync(std::string_view text);
const char* to_string(JournalSync sync);

/// A journal that cannot be read back as it stands (a record corrupt before the end, a header
/// that is not a journal's): what() names the file, the record and the byte.
class JournalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One frame: 4 bytes length of the payload, 4 bytes CRC32 of the payload (both little-endian),
/// then the payload (the record's JSON text).
std::string frame_record(std::string_view payload);

struct JournalScan {
  std::vector<nlohmann::json> records;  // the header first, in file order
  std::uint64_t valid_bytes = 0;        // where the last whole record ends
  std::uint64_t torn_bytes = 0;         // a torn last record's bytes after that (dropped)
};

/// Reads every whole record of a journal's bytes. A last record cut short, or whose checksum
/// fails with nothing but zeros (or nothing) after it, is torn and reported in torn_bytes; a
/// record that fails its checksum with records after it throws JournalError.
JournalScan scan_journal(std::string_view bytes, const std::string& file_name);
/// The file's bytes, scanned; throws std::runtime_error when it cannot be read.
JournalScan read_journal(const std::filesystem::path& file);

/// Appends records to a journal file from one thread (the tick thread) without waiting on the
/// disk: a writer thread writes them in groups and syncs as the mode says. A record's
/// `on_durable` runs on the writer thread once the record is on disk (always) or written (the
/// other modes); it must only hand something on (post a reply), never block.
class JournalWriter {
 public:
  /// Opens `file` for appending after its first `keep_bytes` (the rest, a torn tail, is cut off);
  /// creates it when absent. Throws std::runtime_error when it cannot.
  JournalWriter(const std::filesystem::path& file, JournalSync sync, std::uint64_t keep_bytes);
  ~JournalWriter();
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;

  JournalSync sync() const { return sync_; }
  const std::filesystem::path& file() const { return file_; }
  void append(std::string_view payload, std::function<void()> on_durable = {});
  /// Writes and syncs everything appended so far, runs its callbacks, and stops the writer.
  void close();

 private:
  void writer_loop();
  bool write_all(const std::string& bytes);

  std::filesystem::path file_;
  JournalSync sync_;
  int fd_ = -1;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::string pending_;
  std::vector<std::function<void()>> pending_callbacks_;
  bool stop_ = false;
  std::thread writer_;
};

}  // namespace drm1::server
