// The users file and its salted token hashes (OpenSSL's SHA-256 and random bytes).
#include "server/users.hpp"

#include <openssl/evp.h>
#include <openssl/rand.h>

#include <array>
#include <fstream>
#include <sstream>
#include <vector>

#include "protocol/wire.hpp"
#include "server/asio.hpp"

namespace drm1::server {
namespace {

std::string to_hex(const unsigned char* data, std::size_t n) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    out += kDigits[data[i] >> 4];
    out += kDigits[data[i] & 0xf];
  }
  return out;
}

std::optional<std::vector<unsigned char>> from_hex(std::string_view hex) {
  if (hex.size() % 2 != 0) return std::nullopt;
  std::vector<unsigned char> out;
  for (std::size_t i = 0; i < hex.size(); i += 2) {
    int v = 0;
    for (int k = 0; k < 2; ++k) {
      const char c = hex[i + static_cast<std::size_t>(k)];
      int d = -1;
      if (c >= '0' && c <= '9') d = c - '0';
      if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
      if (d < 0) return std::nullopt;
      v = v * 16 + d;
    }
    out.push_back(static_cast<unsigned char>(v));
  }
  return out;
}

std::string random_hex(std::size_t bytes) {
  std::vector<unsigned char> b(bytes);
  if (RAND_bytes(b.data(), static_cast<int>(b.size())) != 1)
    throw UsersFileError("the system's random source failed");
  return to_hex(b.data(), b.size());
}

std::string salted_hash(std::string_view salt_hex, std::string_view token) {
  const auto salt = from_hex(salt_hex);
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int length = 0;
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  const bool ok = ctx && salt && EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr) == 1 &&
                  EVP_DigestUpdate(ctx, salt->data(), salt->size()) == 1 &&
                  EVP_DigestUpdate(ctx, token.data(), token.size()) == 1 &&
                  EVP_DigestFinal_ex(ctx, digest.data(), &length) == 1;
  EVP_MD_CTX_free(ctx);
  if (!ok) throw UsersFileError("SHA-256 failed");
  return to_hex(digest.data(), length);
}

bool same_text(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    diff = static_cast<unsigned char>(diff | (a[i] ^ b[i]));
  return diff == 0;
}

std::map<std::string, User, std::less<>> read_users(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw UsersFileError(path.string() + ": cannot be read");
  std::map<std::string, User, std::less<>> users;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto where = path.string() + ":" + std::to_string(number) + ": ";
    const auto hash_mark = line.find('#');
    if (hash_mark != std::string::npos) line.resize(hash_mark);
    std::istringstream fields(line);
    std::vector<std::string> f;
    for (std::string w; fields >> w;) f.push_back(w);
    if (f.empty()) continue;
    if (f.size() != 4)
      throw UsersFileError(where + "expected 'name role salt hash', got " +
                           std::to_string(f.size()) + " fields");
    User u;
    u.name = f[0];
    if (!protocol::is_safe_name(u.name))
      throw UsersFileError(where + "a user name is 1 to 64 of A-Z a-z 0-9 _ -");
    const auto role = role_from_string(f[1]);
    if (!role) throw UsersFileError(where + "the role must be observer, pilot or admin");
    u.role = *role;
    u.salt_hex = f[2];
    u.hash_hex = f[3];
    if (u.salt_hex.size() != 32 || !from_hex(u.salt_hex))
      throw UsersFileError(where + "the salt must be 32 lowercase hexadecimal digits");
    if (u.hash_hex.size() != 64 || !from_hex(u.hash_hex))
      throw UsersFileError(where + "the hash must be 64 lowercase hexadecimal digits");
    if (users.count(u.name)) throw UsersFileError(where + "user '" + u.name + "' is listed twice");
    users.emplace(u.name, std::move(u));
  }
  return users;
}

}  // namespace

std::optional<Role> role_from_string(std::string_view s) {
  if (s == "observer") return Role::Observer;
  if (s == "pilot") return Role::Pilot;
  if (s == "admin") return Role::Admin;
  return std::nullopt;
}

UserTable UserTable::load(const std::filesystem::path& path) {
  UserTable t;
  t.users_ = read_users(path);
  if (t.users_.empty()) throw UsersFileError(path.string() + ": lists no users");
  return t;
}

const User* UserTable::verify(std::string_view name, std::string_view token) const {
  const auto it = users_.find(name);
  if (it == users_.end()) return nullptr;
  return same_text(salted_hash(it->second.salt_hex, token), it->second.hash_hex) ? &it->second
                                                                                 : nullptr;
}

std::string add_user(const std::filesystem::path& path, const std::string& name,
                     const std::string& role) {
  if (!protocol::is_safe_name(name))
    throw UsersFileError("a user name is 1 to 64 of A-Z a-z 0-9 _ -");
  if (!role_from_string(role)) throw UsersFileError("the role must be observer, pilot or admin");
  if (std::filesystem::exists(path) && read_users(path).count(name))
    throw UsersFileError(path.string() + ": user '" + name + "' is there already");
  const std::string token = random_hex(16);
  const std::string salt = random_hex(16);
  std::ofstream out(path, std::ios::app);
  out << name << ' ' << role << ' ' << salt << ' ' << salted_hash(salt, token) << '\n';
  out.flush();
  if (!out) throw UsersFileError(path.string() + ": cannot be written");
  return token;
}

bool is_loopback_host(const std::string& host) {
  if (host == "localhost") return true;
  boost::system::error_code ec;
  const auto address = asio::ip::make_address(host, ec);
  return !ec && address.is_loopback();
}

}  // namespace drm1::server
