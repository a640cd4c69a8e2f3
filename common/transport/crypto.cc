#include "common/transport/crypto.h"

#include <cstdlib>

#include <sodium.h>

#include <cstring>

namespace mimic {
namespace {

constexpr char kSaltContext[] = "mimic/v1/pwhash-salt";

void EnsureSodium() {
  static const bool ok = sodium_init() >= 0;
  MIMIC_CHECK(ok);
}

void StoreLe64(uint8_t* p, uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}

struct NonceAd {
  std::array<uint8_t, crypto_aead_xchacha20poly1305_ietf_NPUBBYTES> nonce{};
  std::array<uint8_t, 17> ad{};
};

NonceAd MakeNonceAd(Direction dir, uint64_t session_id, uint64_t sequence) {
  static_assert(crypto_aead_xchacha20poly1305_ietf_NPUBBYTES == 24);
  NonceAd n;
  n.nonce[0] = static_cast<uint8_t>(dir);
  StoreLe64(&n.nonce[8], session_id);
  StoreLe64(&n.nonce[16], sequence);
  n.ad[0] = static_cast<uint8_t>(dir);
  StoreLe64(&n.ad[1], session_id);
  StoreLe64(&n.ad[9], sequence);
  return n;
}

}  // namespace

StatusOr<SessionKey> DeriveSessionKey(std::string_view passphrase) {
  EnsureSodium();
  if (passphrase.empty()) return InvalidArgument("--key: the passphrase must not be empty");
  std::array<uint8_t, crypto_pwhash_SALTBYTES> salt{};
  crypto_generichash(salt.data(), salt.size(), reinterpret_cast<const uint8_t*>(kSaltContext),
                     sizeof(kSaltContext) - 1, nullptr, 0);
  SessionKey key;
  static_assert(sizeof(key.bytes) == crypto_aead_xchacha20poly1305_ietf_KEYBYTES);
  if (crypto_pwhash(key.bytes.data(), key.bytes.size(), passphrase.data(), passphrase.size(),
                    salt.data(), crypto_pwhash_OPSLIMIT_INTERACTIVE,
                    crypto_pwhash_MEMLIMIT_INTERACTIVE, crypto_pwhash_ALG_ARGON2ID13) != 0) {
    return Unavailable("--key: out of memory deriving the key (crypto_pwhash needs 64 MiB)");
  }
  return key;
}

StatusOr<std::optional<std::string>> ResolvePassphrase(bool flag_given,
                                                       const std::string& flag_value) {
  if (flag_given) {
    if (flag_value.empty()) return InvalidArgument("--key: the passphrase must not be empty");
    return std::optional<std::string>(flag_value);
  }
  const char* env = std::getenv(kKeyEnvVar);
  if (env == nullptr) return std::optional<std::string>();
  if (*env == '\0') {
    return InvalidArgument(std::string(kKeyEnvVar) + ": the passphrase must not be empty");
  }
  return std::optional<std::string>(env);
}

CookieSecret RandomCookieSecret() {
  EnsureSodium();
  CookieSecret s;
  randombytes_buf(s.data(), s.size());
  return s;
}

std::string HandshakeCookie(const CookieSecret& secret, std::string_view peer, uint64_t nonce,
                            uint64_t epoch) {
  EnsureSodium();
  crypto_generichash_state st;
  crypto_generichash_init(&st, secret.data(), secret.size(), 16);
  crypto_generichash_update(&st, reinterpret_cast<const uint8_t*>(peer.data()), peer.size());
  uint8_t le[16];
  StoreLe64(&le[0], nonce);
  StoreLe64(&le[8], epoch);
  crypto_generichash_update(&st, le, sizeof(le));
  std::string out(16, '\0');
  crypto_generichash_final(&st, reinterpret_cast<uint8_t*>(out.data()), out.size());
  return out;
}

bool ConstantTimeEqual(std::string_view a, std::string_view b) {
  EnsureSodium();
  return a.size() == b.size() && sodium_memcmp(a.data(), b.data(), a.size()) == 0;
}

std::string SealBytes(const SessionKey& key, Direction dir, uint64_t session_id, uint64_t sequence,
                      std::string_view plaintext) {
  EnsureSodium();
  const NonceAd n = MakeNonceAd(dir, session_id, sequence);
  std::string out(plaintext.size() + crypto_aead_xchacha20poly1305_ietf_ABYTES, '\0');
  unsigned long long out_len = 0;
  crypto_aead_xchacha20poly1305_ietf_encrypt(
      reinterpret_cast<uint8_t*>(out.data()), &out_len,
      reinterpret_cast<const uint8_t*>(plaintext.data()), plaintext.size(), n.ad.data(),
      n.ad.size(), nullptr, n.nonce.data(), key.bytes.data());
  out.resize(out_len);
  return out;
}

std::optional<std::string> OpenBytes(const SessionKey& key, Direction dir, uint64_t session_id,
                                     uint64_t sequence, std::string_view ciphertext) {
  EnsureSodium();
  if (ciphertext.size() < crypto_aead_xchacha20poly1305_ietf_ABYTES) return std::nullopt;
  const NonceAd n = MakeNonceAd(dir, session_id, sequence);
  std::string out(ciphertext.size() - crypto_aead_xchacha20poly1305_ietf_ABYTES, '\0');
  unsigned long long out_len = 0;
  if (crypto_aead_xchacha20poly1305_ietf_decrypt(
          reinterpret_cast<uint8_t*>(out.data()), &out_len, nullptr,
          reinterpret_cast<const uint8_t*>(ciphertext.data()), ciphertext.size(), n.ad.data(),
          n.ad.size(), n.nonce.data(), key.bytes.data()) != 0) {
    return std::nullopt;
  }
  out.resize(out_len);
  return out;
}

uint64_t RandomU64() {
  EnsureSodium();
  uint64_t v = 0;
  randombytes_buf(&v, sizeof(v));
  return v;
}

bool ReplayWindow::BitSet(uint64_t offset) const {
  return (bits_[offset / 64] >> (offset % 64)) & 1u;
}

bool ReplayWindow::Check(uint64_t seq) const {
  if (!any_ || seq > highest_) return true;
  const uint64_t offset = highest_ - seq;
  if (offset >= kWindow) return false;
  return !BitSet(offset);
}

void ReplayWindow::Mark(uint64_t seq) {
  if (!any_) {
    any_ = true;
    highest_ = seq;
    bits_ = {};
    bits_[0] = 1;
    return;
  }
  if (seq > highest_) {
    const uint64_t shift = seq - highest_;
    if (shift >= kWindow) {
      bits_ = {};
    } else {
      // Shift the whole bitmap left by `shift` (towards older offsets).
      std::array<uint64_t, kWindow / 64> shifted{};
      for (uint64_t i = 0; i < kWindow; ++i) {
        if (BitSet(i) && i + shift < kWindow) {
          shifted[(i + shift) / 64] |= uint64_t{1} << ((i + shift) % 64);
        }
      }
      bits_ = shifted;
    }
    highest_ = seq;
    bits_[0] |= 1;
    return;
  }
  const uint64_t offset = highest_ - seq;
  if (offset < kWindow) bits_[offset / 64] |= uint64_t{1} << (offset % 64);
}

}  // namespace mimic
