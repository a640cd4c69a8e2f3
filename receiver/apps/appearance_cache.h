// The receiver's side of the sender's appearance, as mimic-recv's flags:
// whether it takes one at all (--no-appearance: every offer declined, so
// the sender sends no pixels) and the cache of those it has shown, keyed
// by their hash (--appearance-cache DIR; default
// $XDG_CACHE_HOME/mimic/appearance, else ~/.cache/mimic/appearance;
// "" keeps none), so a sender seen before is drawn at once and sends
// nothing.
//
// Thread-safety: the lookup runs on the io thread, the store on the render
// loop's; the cache is files written atomically, so the two never see half
// a file.
#pragma once

#include <string>

#include "common/base/flags.h"
#include "receiver/pipeline/network_source.h"
#include "receiver/pipeline/receiver.h"

namespace mimic {

struct AppearanceFlags {
  bool none = false;
  std::string cache_dir = "-";  // "-": the default directory
};

void AddAppearanceFlags(Flags& flags, AppearanceFlags* options);
// The cache directory the flags name ("" for none).
std::string AppearanceCacheDir(const AppearanceFlags& options);
// Sets the session's acceptance and cache lookup, and the receiver's store.
void ApplyAppearanceFlags(const AppearanceFlags& options, NetworkSourceOptions* network,
                          ReceiverOptions* receiver);

}  // namespace mimic
