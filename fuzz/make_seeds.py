#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets from real recordings of the simulator.

    fuzz/make_seeds.py build/bin/robot

Recordings (`robot sim ... --out`) seed the MCAP, replay and ToF-recording targets; their messages'
CDR payloads seed the ROS message decoders. Each seed stays under ~200 KB. The damaged recordings a
hostile tester found (footer past the end of the file, a flipped stamp in a file without CRCs) are
written as regression inputs beside them. Inputs that crashed a fuzzer (crash-*, kept as found) are
not touched. Deterministic: the simulator is seeded, the random bytes come from a fixed seed. The
recordings are stored without the .mcap extension, which .gitignore keeps out of the repository.
"""
import os
import random
import struct
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
CORPUS = os.path.join(HERE, "corpus")
SOURCE = os.path.dirname(HERE)


def records(b, start, end):
    out, p = [], start
    while p + 9 <= end:
        op, n = b[p], struct.unpack_from("<Q", b, p + 1)[0]
        if n > end - p - 9:
            break
        out.append((p, op, n))
        p += 9 + n
    return out


def layout(b):
    footer = len(b) - 8 - 29
    assert b[footer] == 0x02, "no footer"
    summary_start = struct.unpack_from("<Q", b, footer + 9)[0]
    return footer, summary_start, records(b, 8, summary_start or footer)


def messages(b):
    """(record position, topic, schema name, sequence, payload) of every message in the chunks."""
    _, _, recs = layout(b)
    schemas, channels, out = {}, {}, []
    for p, op, n in recs:
        if op != 0x06:
            continue
        body = p + 9
        clen = struct.unpack_from("<I", b, body + 28)[0]
        for q, iop, il in records(b, body + 32 + clen + 8, p + 9 + n):
            if iop == 0x03:
                sid = struct.unpack_from("<H", b, q + 9)[0]
                ln = struct.unpack_from("<I", b, q + 11)[0]
                schemas[sid] = bytes(b[q + 15:q + 15 + ln]).decode()
            elif iop == 0x04:
                cid, sid = struct.unpack_from("<HH", b, q + 9)
                ln = struct.unpack_from("<I", b, q + 13)[0]
                channels[cid] = (bytes(b[q + 17:q + 17 + ln]).decode(), schemas.get(sid, ""))
            elif iop == 0x05:
                cid, seq = struct.unpack_from("<HI", b, q + 9)
                topic, schema = channels[cid]
                out.append((q, topic, schema, seq, bytes(b[q + 9 + 22:q + 9 + il])))
    return out


def zero_crcs(b):
    footer, _, recs = layout(b)
    for p, op, _ in recs:
        if op == 0x06:
            b[p + 9 + 24:p + 9 + 28] = bytes(4)
        if op == 0x0F:
            b[p + 9:p + 13] = bytes(4)
    b[footer + 25:footer + 29] = bytes(4)


def footer_past_end(src):
    """The crash: data end opcode changed, footer's summary start past the end, size a multiple of 4096."""
    b = bytearray(src)
    footer, _, recs = layout(b)
    for p, op, _ in recs:
        if op == 0x0F:
            b[p] = 0x10
    head = b[:footer]
    pad = (-(len(head) + 9 + 29 + 8)) % 4096
    head += bytes([0x80]) + struct.pack("<Q", pad) + bytes(pad)
    total = len(head) + 29 + 8
    out = head + bytes([0x02]) + struct.pack("<QQQI", 20, total + 4096, 0, 0) + b[-8:]
    assert len(out) % 4096 == 0
    return bytes(out)


def flipped_wheel_stamp(src, sequence):
    """The hang: CRCs all 0, the third byte of one wheel reading's header stamp (seconds) flipped."""
    b = bytearray(src)
    zero_crcs(b)
    for q, topic, _, seq, _ in messages(b):
        if topic == "/wheels/joint_states" and seq == sequence:
            b[q + 9 + 22 + 4 + 2] ^= 0xEC
            return bytes(b)
    raise SystemExit("no wheel reading %d" % sequence)


def write(name, data):
    path = os.path.join(CORPUS, name)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)
    assert len(data) <= 210_000, "%s: %d bytes, over the seed budget" % (name, len(data))


def sim(robot, tmp, scenario, seconds):
    out = os.path.join(tmp, "%s_%s.mcap" % (scenario, seconds))
    subprocess.run([robot, "sim", scenario, "--seconds", seconds, "--out", out], check=True, stdout=subprocess.DEVNULL)
    with open(out, "rb") as f:
        return f.read()


def main():
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    robot = sys.argv[1]
    rng = random.Random(10)
    with tempfile.TemporaryDirectory() as tmp:
        square_1s = sim(robot, tmp, "square", "1")
        square_short = sim(robot, tmp, "square", "0.2")
        tof = sim(robot, tmp, "tof_square", "0.01")  # one depth + amplitude frame pair: ~170 KB
    zero = bytearray(square_short)
    zero_crcs(zero)
    for target in ("mcap", "replay_log"):
        write(target + "/square_1s", square_1s)
        write(target + "/square_0.2s", square_short)
        write(target + "/square_0.2s_zero_crcs", bytes(zero))
        write(target + "/square_0.2s_cut", square_short[: len(square_short) * 2 // 3])
        write(target + "/regress_footer_past_end", footer_past_end(square_short))
        write(target + "/regress_flipped_wheel_stamp", flipped_wheel_stamp(square_short, 15))
    write("mcap/tof_square_0.01s", tof)
    write("mcap/regress_magic_random", square_short[:8] + bytes(rng.getrandbits(8) for _ in range(8192)))
    write("tof_recording/tof_square_0.01s", tof)
    write("tof_recording/square_0.2s", square_short)
    write("tof_recording/regress_footer_past_end", footer_past_end(tof))

    # One CDR payload of each recorded type (the smallest of each topic), plus a BaseCommand.
    seen = {}
    for _, topic, schema, _, payload in messages(bytearray(tof)) + messages(bytearray(square_short)):
        key = schema.split("/")[-1] + "_" + topic.strip("/").replace("/", "_")
        if key not in seen or len(payload) < len(seen[key]):
            seen[key] = payload
    for key, payload in seen.items():
        if len(payload) <= 210_000:
            write("ros_messages/" + key, payload)
    frame = b"base_link\0"
    cmd = b"\0\x01\0\0" + struct.pack("<iI", 12, 500) + struct.pack("<I", len(frame)) + frame
    cmd += bytes((-(len(cmd) - 4)) % 8) + struct.pack("<dd", 1.5, -0.5) + b"\x01"
    write("ros_messages/BaseCommand", cmd)

    # Legacy MTData: acc, gyr, mag (9 x float32), quaternion (4 x float32), counter (uint16), big-endian.
    def legacy(acc, gyr, mag, q, counter):
        return struct.pack(">13fH", *acc, *gyr, *mag, *q, counter)
    write("mtdata_legacy/at_rest", legacy((0, 0, 9.81), (0, 0, 0), (0.3, 0, -0.5), (1, 0, 0, 0), 1))
    write("mtdata_legacy/turning", legacy((0.2, -0.1, 9.7), (0.01, -0.02, 0.5), (0.2, 0.2, -0.5), (0.92, 0, 0, 0.38), 65535))
    write("mtdata_legacy/wrong_length", legacy((0, 0, 9.81), (0, 0, 0), (0, 0, 0), (1, 0, 0, 0), 7)[:50])

    # Wheel drives (see wheel_drives_fuzz.cpp for the format): set-up answered, then running traffic.
    def frame_op(which, dlc, payload):
        return bytes([0, which, 0, dlc]) + payload.ljust(8, b"\0")
    def cycle(ms):
        return bytes([1, ms])
    running = bytearray([0x03])
    for k in range(20):
        for node in (0, 1):
            sw = 0x0627 if k < 10 else 0x0637  # ready to switch on -> operation enabled
            running += frame_op(0 + 5 * node, 6, struct.pack("<Hi", sw, 1000 * k))
            running += frame_op(1 + 5 * node, 4, struct.pack("<i", 4000))
            if k % 10 == 0:
                running += frame_op(2 + 5 * node, 1, b"\x05")
        running += cycle(10)
    write("wheel_drives/running", bytes(running))
    fault = bytearray(running)
    fault += frame_op(3, 8, struct.pack("<HB", 0x2310, 0x01) + bytes(5)) + cycle(10) + bytes([2]) + cycle(10)
    fault += frame_op(2, 1, b"\x00") + cycle(10)  # boot-up: a rebooted node
    write("wheel_drives/emcy_reset_reboot", bytes(fault))
    busoff = bytearray(running) + bytes([3]) + struct.pack("<I", 0x40) + bytes(8) + cycle(10)
    busoff += cycle(255) + cycle(255)  # silent drives: heartbeat timeout
    write("wheel_drives/busoff_silence", bytes(busoff))
    write("wheel_drives/setup_unanswered", bytes([0x02]) + cycle(10) * 30)

    # Robot files: the committed ones (not whatever is being edited in the working tree).
    for name in ("sim.yaml", "hil.yaml"):
        text = subprocess.run(["git", "-C", SOURCE, "show", "HEAD:app/config/" + name], check=True, capture_output=True).stdout
        write("robot_config/" + name, text)


if __name__ == "__main__":
    main()
