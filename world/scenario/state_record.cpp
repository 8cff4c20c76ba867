// State records as text: words separated by single blanks, doubles in 17 significant digits.
#include "world/scenario/state_record.hpp"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdlib>

namespace drm1::scenario {

void StateIo::value(int& v) {
  std::int64_t i = v;
  value(i);
  v = static_cast<int>(i);
}

void StateIo::value(bool& v) {
  std::int64_t i = v ? 1 : 0;
  value(i);
  v = i != 0;
}

void StateIo::value(char& v) {
  std::int64_t i = static_cast<unsigned char>(v);
  value(i);
  v = static_cast<char>(i);
}

void StateIo::value(Vec3& v) {
  values(v.x(), v.y(), v.z());
}

void StateIo::value(Quat& v) {
  values(v.w(), v.x(), v.y(), v.z());
}

void StateWriter::word(std::string_view w) {
  if (!text_.empty()) text_ += ' ';
  text_ += w;
}

void StateWriter::value(double& v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  word(buf);
}

void StateWriter::value(std::int64_t& v) {
  word(std::to_string(v));
}

void StateWriter::value(std::uint64_t& v) {
  word(std::to_string(v));
}

void StateWriter::value(std::string& v) {
  word(v.empty() ? "-" : v);
}

StateReader::StateReader(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < text.size() && text[i] != ' ' && text[i] != '\t') ++i;
    if (i > start) words_.emplace_back(text.substr(start, i - start));
  }
}

const std::string* StateReader::next() {
  if (!error_.empty()) return nullptr;
  if (at_ >= words_.size()) {
    error_ = "expected more values (" + std::to_string(words_.size()) +
             " given): a save written by another build?";
    return nullptr;
  }
  return &words_[at_++];
}

void StateReader::value(double& v) {
  const std::string* w = next();
  if (!w) return;
  // strtod, not from_chars: it reads the inf and nan that a timer not yet set may hold.
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(w->c_str(), &end);
  if (end != w->c_str() + w->size() || w->empty()) {
    error_ = "value " + std::to_string(at_) + " '" + *w + "' is not a number";
    return;
  }
  v = x;
}

void StateReader::value(std::int64_t& v) {
  whole(v);
}

void StateReader::value(std::uint64_t& v) {
  whole(v);
}

template <class Int>
void StateReader::whole(Int& v) {
  const std::string* w = next();
  if (!w) return;
  Int x = 0;
  const auto [end, ec] = std::from_chars(w->data(), w->data() + w->size(), x);
  if (ec != std::errc() || end != w->data() + w->size()) {
    error_ = "value " + std::to_string(at_) + " '" + *w + "' is not a whole number";
    return;
  }
  v = x;
}

void StateReader::value(std::string& v) {
  const std::string* w = next();
  if (!w) return;
  v = *w == "-" ? std::string() : *w;
}

std::optional<std::string> StateReader::error() const {
  if (!error_.empty()) return error_;
  if (at_ != words_.size())
    return "expected " + std::to_string(at_) + " values, got " + std::to_string(words_.size()) +
           ": a save written by another build?";
  return std::nullopt;
}

}  // namespace drm1::scenario
