#!/usr/bin/env python3
"""A UDP relay that keeps what it carries: listens on LISTEN_PORT, forwards
the first sender's datagrams to 127.0.0.1:TARGET_PORT and the replies back,
and writes each sender->receiver datagram to DIR/NNNNN.bin (the first
2000). Runs until killed. Usage: wire_tap.py LISTEN_PORT TARGET_PORT DIR
"""
import os
import select
import socket
import sys

listen_port, target_port, out = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
front = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
front.bind(("127.0.0.1", listen_port))
back = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
back.bind(("127.0.0.1", 0))
sender = None
count = 0
while True:
    ready, _, _ = select.select([front, back], [], [])
    if front in ready:
        data, addr = front.recvfrom(65536)
        sender = sender or addr
        if addr == sender:
            if count < 2000:
                with open(os.path.join(out, "%05d.bin" % count), "wb") as f:
                    f.write(data)
                count += 1
            back.sendto(data, ("127.0.0.1", target_port))
    if back in ready:
        data, _ = back.recvfrom(65536)
        if sender:
            front.sendto(data, sender)
