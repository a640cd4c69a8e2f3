// Authenticated encryption for the wire (docs/security.md): a key derived
// from a pre-shared passphrase, XChaCha20-Poly1305-IETF sealing of whole
// serialized Datagrams, and a sliding replay window on the sealed sequence.
//
// Key derivation: crypto_pwhash (Argon2id13, OPSLIMIT/MEMLIMIT_INTERACTIVE)
// over the passphrase, with a salt that is BLAKE2b("mimic/v1/pwhash-salt")
// truncated to 16 bytes. The salt is fixed so both sides derive the same
// key with no round-trip and the receiver never runs Argon2 on behalf of an
// unauthenticated packet (a DoS lever); the price is that one passphrase
// gives the same key in every deployment, so precomputed guesses against a
// captured packet work everywhere. Choose a long passphrase.
//
// Nonce (24 bytes) = direction (1) ‖ 7 zero bytes ‖ session_id (8, LE) ‖
// sequence (8, LE). Associated data = the same 17 meaningful bytes
// (direction ‖ session_id ‖ sequence), so the clear-text envelope fields
// cannot be changed without failing the tag. Each direction counts its own
// sequence from 1 per session; handshake messages use session_id 0 and a
// random 64-bit sequence, so nonces never repeat under one key in practice.
//
// Thread-safety: SessionKey is an immutable value. ReplayWindow is not
// thread-safe (one per session, owned by the session).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "common/base/status.h"

namespace mimic {

// Who sealed a packet; part of the nonce so the two directions of one
// session never share a nonce.
enum class Direction : uint8_t { kSenderToReceiver = 1, kReceiverToSender = 2 };

struct SessionKey {
  std::array<uint8_t, 32> bytes{};
};

// Slow on purpose (about 0.1-0.5 s and 64 MiB): call once at start-up.
StatusOr<SessionKey> DeriveSessionKey(std::string_view passphrase);

// The environment variable a passphrase may come from instead of --key, so
// that it stays out of the process list (mimic-call hands it on this way).
inline constexpr char kKeyEnvVar[] = "MIMIC_KEY";

// Where a program's passphrase comes from: --key when the command line or a
// settings file gave it (`flag_given`, Flags::Given), else MIMIC_KEY when
// it is set. nullopt = neither: the session runs unkeyed. An empty
// passphrase from either is kInvalidArgument (a usage error, exit 2): an
// empty key given on purpose must never mean "no key".
StatusOr<std::optional<std::string>> ResolvePassphrase(bool flag_given,
                                                       const std::string& flag_value);

// Returns ciphertext ‖ tag (plaintext.size() + 16 bytes).
std::string SealBytes(const SessionKey& key, Direction dir, uint64_t session_id,
                      uint64_t sequence, std::string_view plaintext);
// The plaintext, or nullopt if the tag does not verify.
std::optional<std::string> OpenBytes(const SessionKey& key, Direction dir, uint64_t session_id,
                                     uint64_t sequence, std::string_view ciphertext);

// The receiver's handshake cookie (wire.proto, Challenge): keyed BLAKE2b,
// 128 bits, of (peer address text, client nonce, epoch) under a secret the
// receiver draws at start-up and never sends. Stateless: the receiver
// recomputes it to check a Hello, so a flood of Hellos costs no memory.
using CookieSecret = std::array<uint8_t, 32>;
CookieSecret RandomCookieSecret();
std::string HandshakeCookie(const CookieSecret& secret, std::string_view peer, uint64_t nonce,
                            uint64_t epoch);

// Equal contents, in time that does not depend on where they differ.
bool ConstantTimeEqual(std::string_view a, std::string_view b);

// A uniformly random 64-bit value from libsodium's CSPRNG (session ids,
// client nonces, handshake sequences).
uint64_t RandomU64();

// Sliding window over 64-bit sequence numbers (RFC 4303 §3.4.3 style): the
// highest sequence seen plus a bitmap of the kWindow below it. Check()
// before using a packet, Mark() only after its tag verified, so forged
// packets cannot advance the window.
class ReplayWindow {
 public:
  static constexpr uint64_t kWindow = 128;

  // False if `seq` was already marked or is older than the window.
  bool Check(uint64_t seq) const;
  void Mark(uint64_t seq);
  void Reset() { *this = ReplayWindow(); }
  uint64_t highest() const { return highest_; }

 private:
  bool BitSet(uint64_t offset) const;
  uint64_t highest_ = 0;
  bool any_ = false;
  std::array<uint64_t, kWindow / 64> bits_{};  // bit i = highest_ - i seen
};

}  // namespace mimic
