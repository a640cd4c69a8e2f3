#include "receiver/apps/appearance_cache.h"

#include <cstdlib>

#include "common/base/log.h"
#include "common/transport/blob_transfer.h"

namespace mimic {

void AddAppearanceFlags(Flags& flags, AppearanceFlags* o) {
  flags.AddBool("no-appearance", &o->none,
                "take no sender's own face: the generic face, and no pixels sent to us");
  flags.AddString("appearance-cache", &o->cache_dir,
                  "keep the faces of senders seen before here, by hash, so they are not sent "
                  "again (default $XDG_CACHE_HOME/mimic/appearance; \"\" for none)",
                  "DIR");
}

std::string AppearanceCacheDir(const AppearanceFlags& o) {
  if (o.cache_dir != "-") return o.cache_dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0') {
    return std::string(xdg) + "/mimic/appearance";
  }
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    return std::string(home) + "/.cache/mimic/appearance";
  }
  return "";
}

void ApplyAppearanceFlags(const AppearanceFlags& o, NetworkSourceOptions* network,
                          ReceiverOptions* receiver) {
  network->link.session.accept_appearance = !o.none;
  const std::string dir = AppearanceCacheDir(o);
  if (o.none || dir.empty()) return;
  network->link.session.appearance_lookup = [cache = BlobCache(dir)](const BlobHash& hash) {
    return cache.Load(hash);
  };
  receiver->on_appearance = [cache = BlobCache(dir)](const ReceivedAppearance& a) {
    // A cache that cannot be written costs a transfer next time, nothing else.
    if (Status s = cache.Store(a.bytes); !s.ok()) {
      MIMIC_LOG_WARN("appearance: not cached: %s", s.message().c_str());
    }
  };
}

}  // namespace mimic
