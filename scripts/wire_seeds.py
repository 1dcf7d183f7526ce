#!/usr/bin/env python3
"""Writes the wire-format fuzz seeds in fuzz/corpus/wire/ with an encoder
independent of clfnav's C++ one: Python's struct, zlib.crc32 and hmac
(HMAC-SHA-512 truncated to 32 bytes is libsodium's crypto_auth). The tests
decode these files (tests/link/wire_test.cpp), so the two encoders must agree
on every byte (docs/wire.md).

Usage: python3 scripts/wire_seeds.py [--check]
  --check: compare with the files in the tree instead of writing them.
"""
import hashlib
import hmac
import pathlib
import struct
import sys
import zlib

MAGIC = 0x4E464C43
# The key of the version-2 seeds and of the tests: bytes 0, 1, ..., 31. A
# test key, public by design; never one to use.
TEST_KEY = bytes(range(32))
SESSION = 0x1122334455667788
ECHO = 0x0102030405060708


def packet(version, kind, sequence, stamp, payload):
    session = struct.pack("<QQ", SESSION, ECHO) if version == 2 else b""
    tag_size = 32 if version == 2 else 0
    size = 24 + len(session) + len(payload) + tag_size + 4
    body = struct.pack("<IHHIId", MAGIC, version, kind, sequence, size, stamp) + session + payload
    if version == 2:
        body += hmac.new(TEST_KEY, body, hashlib.sha512).digest()[:32]
    return body + struct.pack("<I", zlib.crc32(body))


def state(version):
    # x, y, z, quaternion (w, x, y, z), flags (velocity valid), reserved, v_x, v_y, yaw rate
    payload = struct.pack("<7dII3d", 1.25, -3.5, 0.8, 1.0, 0.0, 0.0, 0.0, 1, 0, 0.4, -0.1, 0.2)
    return packet(version, 1, 7, 12.5, payload)


def command(version):
    # behaviour walk, planner status, stop cause, reserved, waypose index,
    # v_x, v_y, yaw rate, torso yaw, waypose x, y, heading, state sequence, reserved
    payload = struct.pack("<BBBBI7dII", 1, 1, 0, 0, 4, 0.3, 0.05, -0.1, 1.5, 2.0, 3.0, -0.5, 77, 0)
    return packet(version, 2, 9, 3.25, payload)


def main():
    check = "--check" in sys.argv[1:]
    root = pathlib.Path(__file__).resolve().parent.parent / "fuzz" / "corpus" / "wire"
    seeds = {
        "state.bin": state(1),
        "command.bin": command(1),
        "state_v2.bin": state(2),
        "command_v2.bin": command(2),
    }
    differ = []
    for name, data in seeds.items():
        path = root / name
        if check:
            if not path.exists() or path.read_bytes() != data:
                differ.append(name)
        else:
            path.write_bytes(data)
    if differ:
        print("differ from the independent encoder: " + ", ".join(differ))
        return 1
    print(("checked " if check else "wrote ") + ", ".join(seeds))
    return 0


if __name__ == "__main__":
    sys.exit(main())
