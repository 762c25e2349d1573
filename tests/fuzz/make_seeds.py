#!/usr/bin/env python3
"""Writes the binary seed corpora of the frame, cobs and firmware_cmd fuzz targets
(tests/fuzz/NAME/seeds/): well-formed traffic of each message type, as the protocol
(common/protocol/obsctl_protocol.h) lays it out, for the fuzzer to mutate. Run from
anywhere; the seeds are committed, so this is only needed to change them."""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def crc16(data):  # CRC-16/MCRF4XX: reflected 0x1021, init 0xFFFF, no final XOR
    crc = 0xFFFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = (crc >> 1) ^ 0x8408 if crc & 1 else crc >> 1
    return crc


def cobs(data):
    out, block = bytearray(), bytearray()
    for b in data:
        if b == 0:
            out += bytes([len(block) + 1]) + block
            block = bytearray()
        else:
            block.append(b)
            if len(block) == 254:
                out += b"\xff" + block
                block = bytearray()
    return bytes(out + bytes([len(block) + 1]) + block)


def frame(msg_type, seq, payload=b""):
    body = struct.pack("<BH", msg_type, seq) + payload
    return body + struct.pack("<H", crc16(body))


def wire(msg_type, seq, payload=b""):
    return cobs(frame(msg_type, seq, payload)) + b"\x00"


def write(target, name, data):
    folder = os.path.join(HERE, target, "seeds")
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data)


N, M, P = 4, 1, 2  # the robot's (specs/flexible_joint.toml)
sample = struct.pack("<I", 1234) + struct.pack("<%df" % (2 * N + M + P), *[0.5 * i for i in range(2 * N + M + P)])
sample += struct.pack("<IHH", 5210, 0, 1)
ping_reply = struct.pack("<HBBBB", 7, 1, N, M, P) + bytes(range(32))
status_reply = struct.pack("<HBBH", 8, 1, 2, 10) + struct.pack("<9I", 1000, 0, 3, 0, 0, 4000, 5200, 2400, 5300)

# frame: the first byte is the decoder's setup (bit 0: SAMPLE dimensions known).
replies = wire(0xA0, 1, struct.pack("<BH", 2, 5)) + wire(0xA1, 2, struct.pack("<BHB", 5, 6, 4))
write("frame", "replies", b"\x01" + replies)
write("frame", "ping_status", b"\x00" + wire(0x81, 3, ping_reply) + wire(0x87, 4, status_reply))
write("frame", "samples", b"\x01" + b"".join(wire(0x80, 10 + k, sample) for k in range(3)))
write("frame", "garbage_then_frame", b"\x02" + b"\x13\x37\x00\x05\x01" + wire(0xA0, 9, struct.pack("<BH", 1, 1)))

# cobs: the first two bytes are the decoding capacity (little-endian, mod 1024).
write("cobs", "frame", struct.pack("<H", 64) + cobs(frame(0x80, 1, sample)))
write("cobs", "zeros", struct.pack("<H", 16) + bytes(8) + b"\x01\x02\x00\x03")
write("cobs", "long_run", struct.pack("<H", 600) + bytes(range(1, 256)) * 2)
write("cobs", "tight", struct.pack("<H", 3) + cobs(b"\x11\x00\x22\x33"))

# firmware_cmd: what a host sends, every command, some bad.
commands = (wire(0x01, 1) + wire(0x07, 2) + wire(0x02, 3) + wire(0x05, 4, b"\x02") + wire(0x06, 5, struct.pack("<H", 25))
            + wire(0x04, 6) + wire(0x03, 7) + wire(0x07, 8))
write("firmware_cmd", "session", commands)
write("firmware_cmd", "bad_arguments", wire(0x05, 1, b"\x63") + wire(0x06, 2, b"\x00\x00") + wire(0x01, 3, b"\x00"))
bad_crc = bytearray(frame(0x02, 9))
bad_crc[-1] ^= 0x55
write("firmware_cmd", "bad_frames", cobs(bytes(bad_crc)) + b"\x00" + b"\x07\x01\x00" + b"\x05\x01\x02\x03\x04\x05\x06\x07\x00"
      + b"\x00\x00" + wire(0x81, 1, ping_reply) + wire(0x10, 2, bytes(12)))
