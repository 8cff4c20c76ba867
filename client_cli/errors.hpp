// The client's failures as exceptions, each mapped to one of drm1-cli's documented exit codes.
#pragma once

#include <stdexcept>
#include <string>

namespace drm1::client {

/// drm1-cli's exit codes: scripts (and the Docker health check) rely on them.
enum ExitCode : int {
  kExitOk = 0,
  kExitRefused = 1,  // the server refused a request, a key was refused, an assertion failed
  kExitUsage = 2,    // bad command line or bot script
  kExitConnection = 3,  // cannot connect, or the connection was lost
  kExitTimeout = 4,     // a wait, a reply or the whole bot ran out of time
};

/// Bad command line, bad bot script, bad file: nothing was sent yet.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Cannot connect, or the server closed the connection.
struct ConnectionError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A reply, a wait or a whole bot did not finish in time.
struct TimeoutError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The server answered with an `error` message; `code` is one of PROTOCOL.md's error codes.
struct ServerError : std::runtime_error {
  ServerError(std::string c, const std::string& message)
      : std::runtime_error(message), code(std::move(c)) {}
  std::string code;
};

/// A request the server accepted but whose outcome is a refusal or failure (a key the vessel
/// refused, a bot assertion): exit code 1.
struct Refused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace drm1::client
