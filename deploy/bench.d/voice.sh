#!/usr/bin/env bash
# Voice metrics (issue 19): a whole call, face and speech.
#   voice.call_wire_kbps_ipv4          face + Codec2 1300 + all framing (the
#                                      compact framing of wire v5, its bytes
#                                      a datagram by part in the note), IPv4,
#                                      80 ms audio packets (face bundles of
#                                      2 frames: 80 ms at 25 fps), mean over
#                                      tests/data/{franck,cap12,cap13}.mimicrec
#                                      with espeak-ng speech looped
#                                      (mimic-bitrate --audio); target <= 6.0
#   voice.call_wire_kbps_ipv4_3200     the same with Codec2 3200
#   voice.call_wire_kbps_ipv4_opus     the same with Opus at 12 kbit/s
#   voice.av_offset_ms                 median |rendered jaw onset - played
#                                      audio onset| of the scripted speaker
#                                      through the real sessions on loopback
#                                      (mimic-avsync, Codec2 1300); target <= 40
#   voice.av_offset_p95_ms             its p95; target <= 80
#   voice.mouth_to_ear_ms              p95 capture -> play of the speech in the
#                                      same run (no sound card: the device's
#                                      own buffer is not in it); target <= 150
#   voice.loss10_longest_silence_ms    through the impairment relay (10 % loss,
#                                      0-60 ms extra delay), the speaker voicing
#                                      all the time: the longest silence played;
#                                      target <= 100 beyond the lost audio
#   voice.loss10_face_frames_lost      the face's lost + undecodable frames in
#                                      that run, against the same run without
#                                      voice (in the note): unchanged is the target
# Usage: deploy/bench.d/voice.sh OUT_DIR   (writes OUT_DIR/voice.json)
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:?usage: voice.sh OUT_DIR}
bin=build/bin
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
espeak-ng -w "$tmp/speech.wav" "Mimic carries a whole call: the face and the voice together, in one \
session, on links where video calling is impossible. Can you hear me now? Good." 2>/dev/null
ffmpeg -loglevel error -y -i "$tmp/speech.wav" -ar 8000 -ac 1 "$tmp/speech8k.wav"
ffmpeg -loglevel error -y -i "$tmp/speech.wav" -ar 16000 -ac 1 "$tmp/speech16k.wav"
recs=(franck cap12 cap13)
for r in "${recs[@]}"; do
  for mode in 1300 3200 opus; do
    wav=$tmp/speech8k.wav
    [ "$mode" = opus ] && wav=$tmp/speech16k.wav
    "$bin/mimic-bitrate" --recording "tests/data/$r.mimicrec" --no-progress --surface-error=false \
      --frames-per-bundle 2 --audio "$wav" --audio-mode "$mode" --audio-packet-ms 80 \
      --json "$tmp/$r.$mode.json" >/dev/null
  done
done
"$bin/mimic-avsync" --audio-mode 1300 --pulses 30 --json "$tmp/avsync.json" >/dev/null
impair=(--loss 0.1 --net-jitter-ms 60 --pulses 30)
"$bin/mimic-avsync" --audio-mode 1300 "${impair[@]}" --continuous --json "$tmp/loss.json" >/dev/null
"$bin/mimic-avsync" "${impair[@]}" --no-audio --json "$tmp/loss_face.json" >/dev/null
mkdir -p "$out"
python3 - "$tmp" "$out/voice.json" "$(cat /proc/loadavg)" "${recs[@]}" <<'PY'
import json, sys
tmp, dest, load, recs = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
calls = {m: [json.load(open(f"{tmp}/{r}.{m}.json"))["voice_call"] for r in recs]
         for m in ("1300", "3200", "opus")}
mean = lambda rows, k: sum(j[k] for j in rows) / len(rows)
def call_row(name, mode, extra):
    rows = calls[mode]
    parts = (f"face {mean(rows, 'face_kbps'):.3f} + voice {mean(rows, 'voice_kbps'):.3f} + "
             f"framing {mean(rows, 'framing_kbps_ipv4'):.3f} kbit/s, "
             f"{mean(rows, 'packets_per_s'):.2f} datagrams/s; with --key "
             f"{mean(rows, 'sealed_wire_kbps_ipv4'):.3f}")
    each = ", ".join(f"{r} {j['wire_kbps_ipv4']:.3f}" for r, j in zip(recs, rows))
    # Bytes a datagram by part of the compact framing (wire v5), + 28 IPv4/UDP.
    def by_part(key, session):
        m = lambda k: sum(j[key][k] for j in rows) / len(rows)
        return (f"kind {m('kind'):.2f}, {session} {m('session'):.2f}, tag {m('seal_tag'):.2f}, "
                f"time {m('time'):.2f}, face header {m('face_header'):.2f}, "
                f"audio header {m('audio_header'):.2f}")
    bytes_ = (f"; bytes a datagram: {by_part('framing_bytes_per_datagram', 'session id')}"
              f"; with --key: {by_part('sealed_framing_bytes_per_datagram', 'sequence')}")
    return {"name": name, "value": round(mean(rows, "wire_kbps_ipv4"), 4), "unit": "kbit/s",
            "note": extra + parts + " (" + each + ")" + bytes_ +
                    "; mimic-bitrate --frames-per-bundle 2 --audio"}
av = json.load(open(f"{tmp}/avsync.json"))
loss = json.load(open(f"{tmp}/loss.json"))
face_only = json.load(open(f"{tmp}/loss_face.json"))
face_bad = lambda j: j["face_frames_lost"] + j["face_frames_undecodable"]
rows = [
    call_row("voice.call_wire_kbps_ipv4", "1300", "target <= 6.0; Codec2 1300, 80 ms packets: "),
    call_row("voice.call_wire_kbps_ipv4_3200", "3200", "Codec2 3200: "),
    call_row("voice.call_wire_kbps_ipv4_opus", "opus", "Opus 12 kbit/s: "),
    {"name": "voice.av_offset_ms", "value": round(av["median_abs_ms"], 2), "unit": "ms",
     "note": f"target <= 40; median |jaw - audio onset|, mean {av['mean_ms']:.1f} ms "
             f"(+ = face lags), {av['paired']} of {av['audio_onsets']} onsets paired; "
             f"mimic-avsync --audio-mode 1300 --pulses 30; load {load}"},
    {"name": "voice.av_offset_p95_ms", "value": round(av["p95_abs_ms"], 2), "unit": "ms",
     "note": "target <= 80; p95 |jaw - audio onset|, same run"},
    {"name": "voice.mouth_to_ear_ms", "value": round(av["mouth_to_ear_p95_ms"], 2), "unit": "ms",
     "note": f"target <= 150; p95 capture -> play on loopback (p50 {av['mouth_to_ear_p50_ms']:.1f}), "
             "same run; a sound card's buffer adds its own"},
    {"name": "voice.loss10_longest_silence_ms", "value": loss["longest_silence_ms"], "unit": "ms",
     "note": f"target <= 100; 10 % loss, 0-60 ms jitter (mimic-avsync --loss 0.1 --net-jitter-ms 60 "
             f"--continuous): {loss['audio_frames_concealed']} of "
             f"{loss['audio_frames_played'] + loss['audio_frames_concealed']} speech frames "
             f"concealed ({loss['audio_frames_late']} late), mouth to ear p95 "
             f"{loss['mouth_to_ear_p95_ms']:.1f} ms, {loss['datagrams_dropped']} datagrams dropped"},
    {"name": "voice.loss10_face_frames_lost", "value": face_bad(loss), "unit": "frames",
     "note": f"lost + undecodable face frames in that run with voice; {face_bad(face_only)} in the "
             f"same impairment without voice (--no-audio); of {loss['face_frames_received']} received"},
]
with open(dest, "w") as f:
    json.dump(rows, f, indent=2)
PY
