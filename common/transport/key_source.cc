#include "common/transport/key_source.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "common/base/file.h"
#include "common/transport/crypto.h"

namespace mimic {

namespace {
constexpr size_t kMaxKeyFileBytes = 4096;
}  // namespace

void AddKeyFlags(Flags* flags, KeyFlags* k) {
  flags->AddString("key", &k->key,
                   "pre-shared passphrase, the same on both sides (visible in ps: prefer "
                   "--key-file or MIMIC_KEY)",
                   "PASS");
  flags->AddString("key-file", &k->key_file,
                   "read the passphrase from the first line of FILE (mode 600)", "FILE");
}

StatusOr<std::string> ReadKeyFile(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    if (err == ENOENT) return NotFound("--key-file " + path + ": no such file");
    return IoError("--key-file " + path + ": " + std::strerror(err));
  }
  if (!S_ISREG(st.st_mode)) return InvalidArgument("--key-file " + path + ": not a regular file");
  // The same rule as ssh's for a private key: a passphrase others can read
  // is no secret, and one others can write is not ours.
  if ((st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    return InvalidArgument("--key-file " + path + ": mode " + mode +
                           " lets other users read or change it; chmod 600 " + path);
  }
  if (static_cast<size_t>(st.st_size) > kMaxKeyFileBytes) {
    return InvalidArgument("--key-file " + path + ": over 4096 bytes; it holds one passphrase");
  }
  MIMIC_ASSIGN_OR_RETURN(std::string text, ReadFile(path, kMaxKeyFileBytes));
  const size_t end = text.find_first_of("\r\n");
  if (end != std::string::npos) text.resize(end);
  if (text.empty()) return InvalidArgument("--key-file " + path + ": the first line is empty");
  return text;
}

std::vector<std::string> EnvironmentWithKey(const char* const* env, const std::string& passphrase) {
  const std::string prefix = std::string(kKeyEnvVar) + "=";
  std::vector<std::string> out;
  for (const char* const* e = env; e != nullptr && *e != nullptr; ++e) {
    if (std::strncmp(*e, prefix.c_str(), prefix.size()) != 0) out.emplace_back(*e);
  }
  if (!passphrase.empty()) out.push_back(prefix + passphrase);
  return out;
}

Status ResolveKey(const Flags& flags, const KeyFlags& k, std::string* passphrase) {
  const bool key_given = flags.Given("key"), file_given = flags.Given("key-file");
  if (key_given && file_given) return InvalidArgument("give one of --key and --key-file");
  if (file_given) {
    MIMIC_ASSIGN_OR_RETURN(*passphrase, ReadKeyFile(k.key_file));
    return Status::Ok();
  }
  MIMIC_ASSIGN_OR_RETURN(std::optional<std::string> key, ResolvePassphrase(key_given, k.key));
  *passphrase = key.value_or("");
  return Status::Ok();
}

}  // namespace mimic
