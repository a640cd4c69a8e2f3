# mimic_transport: wire validation, sessions, AEAD (libsodium) and the Asio
# UDP endpoint. The session and crypto code is socket-free and unit-tested
# with a ManualClock; only udp_endpoint.cc and links.cc touch the network.
add_library(mimic_transport STATIC
  counters.cc peer_address.cc crypto.cc datagram.cc session_types.cc
  av_mux.cc channel_loss.cc sender_session.cc receiver_session.cc udp_endpoint.cc links.cc
  host_port.cc receiver_stats.cc key_source.cc blob_transfer.cc)
target_link_libraries(mimic_transport PUBLIC mimic_proto mimic_motor mimic_audio mimic_base Boost::boost
  PkgConfig::SODIUM Threads::Threads nlohmann_json::nlohmann_json)
