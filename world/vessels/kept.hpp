// A value kept with the version of the inputs it was made from, made again when they change.
#pragma once

#include <cstdint>
#include <optional>

namespace drm1 {

/// Versions only grow (sums of generation counters), so a different version means the inputs
/// may have changed. The mass sums and joint poses of a vessel are asked for several times a
/// step and change far less often.
template <class T>
class Kept {
 public:
  /// The kept value when it was made at `version`, else `make()`, kept at `version`.
  template <class Make>
  const T& get(std::uint64_t version, Make&& make) {
    if (!value_ || version_ != version) {
      value_.emplace(make());
      version_ = version;
    }
    return *value_;
  }

 private:
  std::uint64_t version_ = 0;
  std::optional<T> value_;
};

}  // namespace drm1
