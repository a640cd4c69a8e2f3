// A live receiver's counters as mimic-recv writes them (--stats-json FILE,
// rewritten atomically once a second while it runs and once at exit), read
// back for mimic-bitrate --counters, and the bitrate between two reads. The
// file and its reader are ReceiverStats (common/transport/receiver_stats.h).
//
// Units: seconds since the receiver started; kbit/s are 1000 bit/s; wire
// rates add 28 bytes of IPv4+UDP header to every datagram received.
// Thread-safety: functions of their arguments.
#pragma once

#include <string>

#include "common/base/status.h"
#include "common/transport/receiver_stats.h"

namespace mimic {

using LiveCounters = ReceiverStats;

// ParseReceiverStats / ReadReceiverStats: kCorrupt naming the first field
// missing or not a non-negative number; kNotFound if the file does not
// exist yet.
inline StatusOr<LiveCounters> ParseLiveCounters(const std::string& json) {
  return ParseReceiverStats(json);
}
inline StatusOr<LiveCounters> ReadLiveCounters(const std::string& path) {
  return ReadReceiverStats(path);
}

struct LiveRates {
  double seconds = 0;         // the span the rates are over
  double payload_kbps = 0;    // codec payload
  double wire_kbps_ipv4 = 0;  // datagrams + 28 bytes of headers each
  double datagrams_per_s = 0;
};
// Rates between two reads of the same receiver (`before` earlier), or over
// its whole run when `before` is null. Zero when no time passed.
LiveRates RatesBetween(const LiveCounters& now, const LiveCounters* before);

// "t 12.0 s | rx 330 lost 0 late 0 dup 0 undecodable 0 rejected 2 |
//  payload 2.61 kbit/s wire 3.89 kbit/s IPv4 (3.0 datagrams/s over 1.0 s)"
std::string DescribeLive(const LiveCounters& now, const LiveRates& rates);

}  // namespace mimic
