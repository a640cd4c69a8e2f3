// Where a program's pre-shared passphrase comes from, so that it never has
// to be on a command line (every user on the machine sees argv in `ps`):
//
//   --key-file FILE  the first line of FILE (its newline dropped); FILE must
//                    be a regular file that neither group nor others can
//                    read or write (chmod 600), or the program stops
//   MIMIC_KEY        the environment: how mimic-call hands the key to its
//                    children and how the systemd unit passes it
//   --key PASS       the command line or a settings file (still accepted;
//                    on the command line it is visible in `ps`)
//
// At most one of --key and --key-file; either wins over MIMIC_KEY. An empty
// passphrase from any source is a usage error (crypto.h, ResolvePassphrase).
//
// Thread-safety: call once, at start-up, on main's thread.
#pragma once

#include <string>
#include <vector>

#include "common/base/flags.h"
#include "common/base/status.h"

namespace mimic {

struct KeyFlags {
  std::string key;       // --key
  std::string key_file;  // --key-file
};

// Adds --key and --key-file to `flags`, pointing into `k`.
void AddKeyFlags(Flags* flags, KeyFlags* k);

// After flags.Parse: sets `*passphrase` to the key, or to "" for an
// unkeyed session (an empty key is never a key: see above). A key file that is missing, not a regular file, open to group or others,
// longer than 4 KiB or empty is an error naming the file (kInvalidArgument
// for the mode and emptiness, which the user fixes with chmod or an editor;
// kNotFound / kIoError when it cannot be read).
Status ResolveKey(const Flags& flags, const KeyFlags& k, std::string* passphrase);

// The environment for a child program that is to use `passphrase`: `env`
// (a null-terminated array, e.g. environ) without any MIMIC_KEY, plus
// MIMIC_KEY=passphrase when it is not empty. A parent hands its key on this
// way instead of on the child's command line.
std::vector<std::string> EnvironmentWithKey(const char* const* env, const std::string& passphrase);

// Reads a key file with the checks above (ResolveKey's --key-file half).
StatusOr<std::string> ReadKeyFile(const std::string& path);

}  // namespace mimic
