#pragma once
/// @file
/// Authenticated LCM messages (docs/lcm-interface.md, "Authentication"): a 32-byte shared key,
/// libsodium's crypto_auth (HMAC-SHA-512-256) over the channel name, a NUL and the encoded
/// message up to its MAC, and replay protection by a per-session counter plus a utime window.
///
/// Every authenticated type ends with `auth_t auth` (session, counter, utime, mac[32]), so the
/// trailer is the last kTrailerBytes of the encoding and is signed and checked in place, without
/// decoding and without allocating.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace evoloco {

/// Bytes of the auth_t trailer at the end of an authenticated message, and of its MAC.
inline constexpr size_t kAuthTrailerBytes = 8 + 8 + 8 + 32;
inline constexpr size_t kMacBytes = 32;
inline constexpr size_t kKeyBytes = 32;

class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads a key file: a regular file of exactly 32 bytes that only its owner can read or write
/// (mode 0600 or 0400). Throws SecurityError naming the file and what is wrong.
std::array<uint8_t, kKeyBytes> load_key_file(const std::filesystem::path& path);

/// Writes a new random key file with mode 0600; refuses to overwrite an existing file.
void write_new_key_file(const std::filesystem::path& path);

/// Why an authenticated message was refused, or kAuthentic.
enum class AuthVerdict : uint8_t {
  kAuthentic = 0,
  kUnauthenticated,  ///< session 0 / no trailer: the sender has no key
  kBadMac,           ///< the MAC does not verify: forged, or tampered with on the way
  kReplayed,  ///< authentic, but its counter did not increase or its utime is outside the window
};
const char* to_string(AuthVerdict v);

/// The trailer of an incoming message, read in place (valid only once the MAC verified).
struct AuthTrailer {
  int64_t session = 0;
  int64_t counter = 0;
  int64_t utime_us = 0;
};

/// Signs outgoing and checks incoming messages with one key (one per bus).
class MessageAuthenticator {
 public:
  explicit MessageAuthenticator(const std::array<uint8_t, kKeyBytes>& key);

  /// Writes the trailer (this sender's session, the next counter, `utime_us`, the MAC) over the
  /// last kAuthTrailerBytes of `message`, an encoded authenticated type of `size` bytes
  /// (at least 8 + kAuthTrailerBytes).
  void sign(const std::string& channel, uint8_t* message, size_t size, int64_t utime_us);

  /// kAuthentic when the MAC verifies (constant time); then `trailer` holds the sender's
  /// session, counter and utime. kUnauthenticated for an all-zero trailer, kBadMac otherwise.
  AuthVerdict check(const std::string& channel, const uint8_t* message, size_t size,
                    AuthTrailer& trailer) const;

  int64_t session() const { return session_; }

 private:
  void mac(const std::string& channel, const uint8_t* message, size_t size, uint8_t* out) const;

  std::array<uint8_t, kKeyBytes> key_;
  int64_t session_;
  int64_t counter_ = 0;  // one counter for every channel: strictly increasing per session
};

/// Replay protection for one receiving channel: per sender session, the counter must increase,
/// and every message's utime must lie within `window_us` of this host's wall clock.
class ReplayGuard {
 public:
  explicit ReplayGuard(int64_t window_us) : window_us_(window_us) {}

  /// kAuthentic (and the counter remembered) or kReplayed. Call only for authentic messages.
  AuthVerdict accept(const AuthTrailer& trailer, int64_t now_us);
  /// Why the newest refusal happened, e.g. "counter 17 not above 20".
  const std::string& last_refusal() const { return last_refusal_; }

 private:
  struct Seen {
    int64_t session = 0;
    int64_t counter = 0;
    int64_t last_use = 0;  // accept() count, to replace the least recently used
  };
  static constexpr size_t kSessions = 8;  // senders remembered per channel

  int64_t window_us_;
  int64_t uses_ = 0;
  std::array<Seen, kSessions> seen_{};
  std::string last_refusal_;
};

}  // namespace evoloco
