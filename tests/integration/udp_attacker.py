#!/usr/bin/env python3
"""The attacker of the session-attack tests (session_attack_test.sh), on loopback.

  tap LISTEN TARGET [--forge-after S] [--capture FILE] [--capture-for S]
      A UDP relay between a sender (which sends to LISTEN) and a receiver at
      TARGET, so the receiver's session is bound to this relay's address:
      what the relay sends is "from the bound peer", as an on-path
      attacker's spoofed packets would be. --forge-after S: S seconds after
      the first FramePacket, one forged FramePacket goes to the receiver
      with the session id of the stream (unkeyed, it is in clear), a first
      frame 100,000 ahead of the newest real one and 8 random payload
      bytes, in the stream's own framing (compact, wire v5, or protobuf).
      --capture FILE: the sender's datagrams of its first --capture-for
      seconds are written to FILE, one hex line each.
  replay FILE TARGET --every S --for S
      Sends every handshake datagram in FILE (plaintext Hellos, or sealed
      datagrams under envelope session id 0) to TARGET from a socket of its
      own, once each S seconds, for S seconds.

Protobuf is read and written by hand (wire.proto field numbers), so the
test needs no Python protobuf package; so is the compact FramePacket
(docs/wire-format.md).
"""
import os
import select
import socket
import sys
import time


def varint(b, i):
    v, shift = 0, 0
    while True:
        c = b[i]
        i += 1
        v |= (c & 0x7F) << shift
        shift += 7
        if c < 0x80:
            return v, i


def fields(b):
    """(number, wire type, value) of each field; value bytes or int."""
    i, out = 0, []
    while i < len(b):
        key, i = varint(b, i)
        num, wt = key >> 3, key & 7
        if wt == 0:
            v, i = varint(b, i)
        elif wt == 1:
            v, i = int.from_bytes(b[i:i + 8], "little"), i + 8
        elif wt == 2:
            n, i = varint(b, i)
            v, i = b[i:i + n], i + n
        elif wt == 5:
            v, i = int.from_bytes(b[i:i + 4], "little"), i + 4
        else:
            raise ValueError("wire type %d" % wt)
        out.append((num, wt, v))
    return out


def enc_varint(v):
    out = bytearray()
    while True:
        c = v & 0x7F
        v >>= 7
        if v:
            out.append(c | 0x80)
        else:
            out.append(c)
            return bytes(out)


def frame_packet(b):
    """(session_id, first_frame, capture_time_us, compact) of a plaintext
    FramePacket with face frames, or None. Compact: the time is the
    packet's 16-bit milliseconds."""
    if b and b[0] & 7 == 7:  # compact; 0x07 alone is sealed
        if b[0] == 0x07 or not b[0] & 0x08 or len(b) < 13:
            return None
        sid = int.from_bytes(b[1:9], "little")
        return sid, varint(b, 11)[0], int.from_bytes(b[9:11], "little"), True
    try:
        top = fields(b)
    except (ValueError, IndexError):
        return None
    for num, wt, v in top:
        if num == 6 and wt == 2:  # Datagram.frames
            f = {n: x for n, _, x in fields(v)}
            return f.get(1, 0), f.get(3, 0), f.get(5, 0), False
    return None


def is_handshake(b):
    try:
        top = fields(b)
    except (ValueError, IndexError):
        return False
    for num, wt, v in top:
        if num == 1:  # Datagram.hello
            return True
        if num == 7 and wt == 2:  # Datagram.sealed: handshake = session id 0
            return dict((n, x) for n, _, x in fields(v)).get(1, 0) == 0
    return False


def forged(session_id, first_frame, capture_time, compact):
    if compact:  # kind: face | id | time | frame | 10 frames, intra | 8 bytes to the end (v7)
        return (b"\x0f" + session_id.to_bytes(8, "little") + capture_time.to_bytes(2, "little") +
                enc_varint(first_frame) + b"\x4a" + os.urandom(8))
    capture_time_us = capture_time
    body = (b"\x09" + session_id.to_bytes(8, "little") +
            b"\x18" + enc_varint(first_frame) + b"\x20" + enc_varint(10) +
            b"\x28" + enc_varint(capture_time_us) +
            b"\x3a\x08" + os.urandom(8) + b"\x40\x01")
    return b"\x32" + enc_varint(len(body)) + body


def tap(listen, target, forge_after, capture, capture_for):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", listen))
    dest = ("127.0.0.1", target)
    client = None
    start = None
    first_frames_at = None
    newest = None
    forged_sent = False
    captured = []
    while True:
        r, _, _ = select.select([s], [], [], 0.05)
        now = time.monotonic()
        if r:
            data, addr = s.recvfrom(2048)
            if addr == dest:
                if client is not None:
                    s.sendto(data, client)
                continue
            client = addr
            if start is None:
                start = now
            if capture and now - start <= capture_for:
                captured.append(data.hex())
                with open(capture + ".tmp", "w") as f:
                    f.write("\n".join(captured) + "\n")
                os.replace(capture + ".tmp", capture)
            fp = frame_packet(data)
            if fp is not None:
                newest = fp
                if first_frames_at is None:
                    first_frames_at = now
            s.sendto(data, dest)
        if (forge_after is not None and not forged_sent and first_frames_at is not None
                and now - first_frames_at >= forge_after and newest is not None):
            sid, first, capture_time, compact = newest
            s.sendto(forged(sid, (first + 100000) % (1 << 32), capture_time, compact), dest)
            forged_sent = True
            print("udp_attacker: forged frame %d sent in session %016x" % (first + 100000, sid),
                  flush=True)


def replay(path, target, every, duration):
    with open(path) as f:
        datagrams = [bytes.fromhex(line.strip()) for line in f if line.strip()]
    hellos = [d for d in datagrams if is_handshake(d)]
    if not hellos:
        sys.exit("udp_attacker: no handshake datagram in %s" % path)
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    end = time.monotonic() + duration
    sent = 0
    while time.monotonic() < end:
        for d in hellos:
            s.sendto(d, ("127.0.0.1", target))
            sent += 1
        time.sleep(every)
    print("udp_attacker: replayed %d handshake datagram(s) %d times" % (len(hellos), sent // len(hellos)),
          flush=True)


def main():
    a = sys.argv[1:]
    opt = lambda name, default=None: float(a[a.index(name) + 1]) if name in a else default
    sopt = lambda name: a[a.index(name) + 1] if name in a else None
    if a and a[0] == "tap":
        tap(int(a[1]), int(a[2]), opt("--forge-after"), sopt("--capture"), opt("--capture-for", 2.0))
    elif a and a[0] == "replay":
        replay(a[1], int(a[2]), opt("--every", 1.0), opt("--for", 10.0))
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
