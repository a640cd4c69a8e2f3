// Cost of the protobuf framing around one bundled frame packet: the part of
// a packet's handling that is not the codec itself.
#include <benchmark/benchmark.h>

#include <string>

#include "common/motor/motor_set.h"
#include "proto/mimic/wire.pb.h"

namespace {

mimic::wire::Datagram MakePacket() {
  mimic::wire::Datagram d;
  auto* f = d.mutable_frames();
  f->set_session_id(0xfedcba9876543210ULL);
  f->set_first_frame(12340);
  f->set_frame_count(10);
  f->set_capture_time_us(123456789);
  f->set_frame_interval_us(33333);
  f->set_payload(std::string(40, '\x5a'));
  return d;
}

void BM_WireSerialize(benchmark::State& state) {
  const auto d = MakePacket();
  std::string bytes;
  for (auto _ : state) {
    d.SerializeToString(&bytes);
    benchmark::DoNotOptimize(bytes.data());
  }
}
BENCHMARK(BM_WireSerialize)->Name("wire.serialize_frame_packet_us");

void BM_WireParse(benchmark::State& state) {
  const std::string bytes = MakePacket().SerializeAsString();
  mimic::wire::Datagram d;
  for (auto _ : state) {
    benchmark::DoNotOptimize(d.ParseFromString(bytes));
  }
}
BENCHMARK(BM_WireParse)->Name("wire.parse_frame_packet_us");

}  // namespace

BENCHMARK_MAIN();
