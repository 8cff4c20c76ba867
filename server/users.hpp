// Who may connect when the server is on a network: a users file of names, roles and salted
// hashes of each user's token (never the token itself). `hello` must then carry the user's
// token, and the user's claims follow it across reconnects.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "server/session.hpp"

namespace drm1::server {

/// A users file that cannot be used: what() names the file, the line and what was wrong.
struct UsersFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct User {
  std::string name;
  Role role = Role::Pilot;
  std::string salt_hex;  // 16 random bytes
  std::string hash_hex;  // SHA-256 of the salt's bytes followed by the token's
};

class UserTable {
 public:
  /// Reads `name role salt hash` lines ('#' comments, blank lines). Throws UsersFileError.
  static UserTable load(const std::filesystem::path& path);
  /// The user whose name and token these are, or none (which of the two was wrong is not said).
  const User* verify(std::string_view name, std::string_view token) const;
  std::size_t size() const { return users_.size(); }

 private:
  std::map<std::string, User, std::less<>> users_;
};

/// A new user: a fresh token (returned, shown once) and its line, appended to `path` (made if
/// missing). Throws UsersFileError for a bad name or role, a name already there, or a file that
/// does not read as a users file.
std::string add_user(const std::filesystem::path& path, const std::string& name,
                     const std::string& role);

/// The role names a users file takes.
std::optional<Role> role_from_string(std::string_view s);

/// An address that only this machine reaches (127.0.0.0/8, ::1, localhost).
bool is_loopback_host(const std::string& host);

}  // namespace drm1::server
