#!/usr/bin/python3
"""The pymavlink side of test_mavlink_pymavlink: an independent MAVLink implementation checks
the frames the bridge's Encoder sends, and writes the frames the bridge's StreamParser reads.

  check-sent FRAMES EXPECTED
      Decodes FRAMES (the Encoder's bytes) with the ardupilotmega dialect's parser
      (robust_parsing off: a bad frame raises), compares every field with EXPECTED (one line a
      frame: NAME SEQ SYSID COMPID field=value...; floats as f:<hex of the float32 bits>; fields
      not listed must be zero) and re-packs every message with pymavlink: the bytes must be the
      Encoder's, so the length (MAVLink 2 trailing-zero truncation) and CRC agree. Prints the
      counts; exits 1 on any error.
  encode-read SEED COUNT FRAMES EXPECTED
      COUNT frames of each message the StreamParser reads, random fields (seeded), in a random
      order; EXPECTED holds what the parser must deliver for each, converted here (independently
      of codec.cpp) to its REP-103 / SI units, doubles as float.hex().
  encode-corrupt DIR
      Small streams with one deliberate fault each (DIR/<case>.bin) and DIR/cases.txt:
      CASE DELIVERED BAD_CRC UNKNOWN_ID OUT_OF_SEQUENCE MAVLINK1 (what StreamParser must count).
Exit 3: pymavlink missing.
"""
import math
import random
import struct
import sys

try:
    from pymavlink.dialects.v20 import ardupilotmega as mavlink
except ImportError as e:
    sys.stderr.write("pymavlink is not installed for %s (%s): run scripts/install_deps "
                     "(make deps)\n" % (sys.executable, e))
    sys.exit(3)

SYSID, COMPID = 1, 1  # the autopilot the StreamParser listens to (ParserParams' defaults)


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def f32_bits(x):
    return struct.unpack("<I", struct.pack("<f", x))[0]


# ------------------------------------------------------------------------------------ check-sent

def parse_expected_value(text):
    if text.startswith("f:"):
        return ("f", [int(t, 16) for t in text[2:].split(",")])
    return ("i", [int(t) for t in text.split(",")])


def field_matches(kind_values, got):
    kind, values = kind_values
    got_list = got if isinstance(got, list) else [got]
    if len(got_list) != len(values):
        return False
    if kind == "f":
        return all(f32_bits(g) == v for g, v in zip(got_list, values))
    return all(g == v for g, v in zip(got_list, values))


def is_zero(value):
    values = value if isinstance(value, list) else [value]
    return all(v == 0 and (not isinstance(v, float) or math.copysign(1.0, v) > 0) for v in values)


def check_sent(frames_path, expected_path):
    with open(frames_path, "rb") as f:
        data = f.read()
    with open(expected_path) as f:
        expected = [line.split() for line in f if line.strip()]
    mav = mavlink.MAVLink(None)
    mav.robust_parsing = False  # the default; said here because the test relies on it
    counts = {"frames": 0, "crc_errors": 0, "length_errors": 0, "other_errors": 0, "lost": 0,
              "field_mismatches": 0, "repack_mismatches": 0, "unknown": 0}
    per_type = {}
    shown = []

    def note(what):
        if len(shown) < 10:
            shown.append(what)

    decoded = []
    mav.buf.extend(data)
    while True:
        try:
            m = mav.parse_char(b"")
        except mavlink.MAVError as err:
            text = str(err.message)
            key = ("crc_errors" if "CRC" in text else
                   "length_errors" if "length" in text else "other_errors")
            counts[key] += 1
            note("pymavlink: " + text)
            continue
        if m is None:
            break
        decoded.append(m)
    if mav.buf_len() != 0:
        counts["other_errors"] += 1
        note("%d bytes left over after the last frame" % mav.buf_len())

    # Frames lost: fewer decoded than sent, or a sequence number that skips.
    counts["lost"] = max(0, len(expected) - len(decoded))
    for i, (m, exp) in enumerate(zip(decoded, expected)):
        counts["frames"] += 1
        name, seq, sysid, compid = exp[0], int(exp[1]), int(exp[2]), int(exp[3])
        per_type[name] = per_type.get(name, 0) + 1
        if isinstance(m, mavlink.MAVLink_unknown):
            counts["unknown"] += 1
            note("frame %d: unknown message id %d" % (i, m.get_msgId()))
            continue
        if (m.get_type() != name.split(":")[0] or m.get_seq() != seq or
                m.get_srcSystem() != sysid or m.get_srcComponent() != compid):
            counts["lost"] += 1
            note("frame %d: got %s seq %d from %d/%d, sent %s" % (
                i, m.get_type(), m.get_seq(), m.get_srcSystem(), m.get_srcComponent(),
                " ".join(exp[:4])))
            continue
        listed = {}
        for item in exp[4:]:
            k, v = item.split("=", 1)
            listed[k] = parse_expected_value(v)
        bad = [k for k, v in listed.items() if not field_matches(v, getattr(m, k))]
        bad += [k for k in m.get_fieldnames() if k not in listed and not is_zero(getattr(m, k))]
        if bad:
            counts["field_mismatches"] += 1
            note("frame %d (%s seq %d): fields %s differ: got %s" % (
                i, name, seq, ",".join(bad), {k: getattr(m, k) for k in bad}))
        # pymavlink's own encoding of the same message from the same source.
        mav2 = mavlink.MAVLink(None, srcSystem=sysid, srcComponent=compid)
        mav2.seq = seq
        if bytes(m.pack(mav2)) != bytes(m.get_msgbuf()):
            counts["repack_mismatches"] += 1
            note("frame %d (%s seq %d): pymavlink packs %s, the encoder sent %s" % (
                i, name, seq, bytes(m.pack(mav2)).hex(), bytes(m.get_msgbuf()).hex()))
    for name in sorted(per_type):
        print("type %s %d" % (name, per_type[name]))
    for line in shown:
        print("error " + line)
    print("pymavlink " + " ".join("%s %d" % kv for kv in counts.items()))
    failed = any(v for k, v in counts.items() if k != "frames") or counts["frames"] != len(expected)
    return 1 if failed else 0


# ----------------------------------------------------------------------------------- encode-read

INT_RANGES = {"uint8_t": (0, 2**8 - 1), "int8_t": (-2**7, 2**7 - 1),
              "uint16_t": (0, 2**16 - 1), "int16_t": (-2**15, 2**15 - 1),
              "uint32_t": (0, 2**32 - 1), "int32_t": (-2**31, 2**31 - 1),
              "uint64_t": (0, 2**64 - 1), "int64_t": (-2**63, 2**63 - 1)}
SPECIAL_FLOATS = [0.0, -0.0, f32(1e-45), -f32(1e-45), f32(3.4028234e38), -f32(3.4028234e38)]


def random_float32(rng):
    """Any finite float32: random bits (all exponents, subnormals), sometimes an edge value."""
    if rng.random() < 0.05:
        return rng.choice(SPECIAL_FLOATS)
    while True:
        x = struct.unpack("<f", struct.pack("<I", rng.getrandbits(32)))[0]
        if math.isfinite(x):
            return x


def random_fields(rng, cls):
    """Every field of the message random over its whole type (extensions included)."""
    values = {}
    lengths = dict(zip(cls.ordered_fieldnames, cls.array_lengths))  # in wire order
    for name, ftype in zip(cls.fieldnames, cls.fieldtypes):
        length = lengths[name]
        def one():
            if ftype in ("float", "double"):
                return random_float32(rng)
            lo, hi = INT_RANGES[ftype]
            return rng.randint(lo, hi)
        values[name] = [one() for _ in range(length)] if length else one()
    return values


def qmul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw)


SQRT_HALF = math.sqrt(0.5)
ENU_FROM_NED = (0.0, SQRT_HALF, SQRT_HALF, 0.0)  # x <-> y, z flipped: pi about (1,1,0)/sqrt2
FRD_FROM_FLU = (0.0, 1.0, 0.0, 0.0)              # pi about x


def flu(x, y, z):
    return (x, -y, -z)


def attitude_expectation(q_ned_frd, rates):
    n = math.sqrt(sum(c * c for c in q_ned_frd))
    q = tuple(c / n for c in q_ned_frd)
    w, x, y, z = q
    heading = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return list(qmul(qmul(ENU_FROM_NED, q), FRD_FROM_FLU)) + list(flu(*rates)) + [heading]


def random_unit_quaternion(rng):
    while True:
        q = [rng.gauss(0.0, 1.0) for _ in range(4)]
        n = math.sqrt(sum(c * c for c in q))
        if n > 1e-3:
            return [f32(c / n) for c in q]


def make_read_frame(rng, kind):
    """(message, expected tokens) for one frame of `kind` with random fields; the fields the
    parser checks are drawn within what it accepts (see docs/testing.md)."""
    cls = {"heartbeat": mavlink.MAVLink_heartbeat_message,
           "attitude_quaternion": mavlink.MAVLink_attitude_quaternion_message,
           "attitude": mavlink.MAVLink_attitude_message,
           "highres_imu": mavlink.MAVLink_highres_imu_message,
           "scaled_imu": mavlink.MAVLink_scaled_imu_message,
           "distance_sensor": mavlink.MAVLink_distance_sensor_message,
           "battery_status": mavlink.MAVLink_battery_status_message,
           "sys_status": mavlink.MAVLink_sys_status_message,
           "timesync": mavlink.MAVLink_timesync_message,
           "command_ack": mavlink.MAVLink_command_ack_message}[kind]
    v = random_fields(rng, cls)
    if kind == "heartbeat":
        exp = ["heartbeat", v["type"], v["autopilot"], v["base_mode"], v["custom_mode"],
               v["system_status"], int(v["base_mode"] & 128 != 0)]
    elif kind == "attitude_quaternion":
        v["q1"], v["q2"], v["q3"], v["q4"] = random_unit_quaternion(rng)  # norm checked: 1 +- 0.01
        exp = ["attitude", cls.id, v["time_boot_ms"] * 1e-3] + attitude_expectation(
            (v["q1"], v["q2"], v["q3"], v["q4"]), (v["rollspeed"], v["pitchspeed"], v["yawspeed"]))
    elif kind == "attitude":
        v["roll"] = f32(rng.uniform(-math.pi, math.pi))
        v["pitch"] = f32(rng.uniform(-1.5, 1.5))  # away from +-pi/2, where heading is undefined
        v["yaw"] = f32(rng.uniform(-math.pi, math.pi))

        def axis(angle, i):
            q = [math.cos(0.5 * angle), 0.0, 0.0, 0.0]
            q[1 + i] = math.sin(0.5 * angle)
            return tuple(q)
        q = qmul(qmul(axis(v["yaw"], 2), axis(v["pitch"], 1)), axis(v["roll"], 0))
        exp = ["attitude", cls.id, v["time_boot_ms"] * 1e-3] + attitude_expectation(
            q, (v["rollspeed"], v["pitchspeed"], v["yawspeed"]))
    elif kind == "highres_imu":
        # 0 (a sender that does not fill it) or accelerometer and gyroscope both updated.
        v["fields_updated"] = 0 if rng.random() < 0.1 else v["fields_updated"] | 0x3F
        exp = (["imu", cls.id, v["time_usec"] * 1e-6] + list(flu(v["xacc"], v["yacc"], v["zacc"])) +
               list(flu(v["xgyro"], v["ygyro"], v["zgyro"])) + [1])
    elif kind == "scaled_imu":
        g = 9.80665e-3  # m/s^2 per mg
        a = flu(v["xacc"], v["yacc"], v["zacc"])
        w = flu(v["xgyro"], v["ygyro"], v["zgyro"])
        exp = (["imu", cls.id, v["time_boot_ms"] * 1e-3] + [c * g for c in a] +
               [c * 1e-3 for c in w] + [0])
    elif kind == "distance_sensor":
        v["orientation"] = 25  # only the downward range is used (others: not_used)
        exp = ["range", v["time_boot_ms"] * 1e-3, v["current_distance"] * 0.01,
               v["min_distance"] * 0.01, v["max_distance"] * 0.01,
               -1.0 if v["covariance"] == 255 else v["covariance"] * 1e-4, v["id"], 25]
    elif kind in ("battery_status", "sys_status"):
        v["battery_remaining"] = rng.randint(-1, 100)  # percent, -1 unknown
        if kind == "battery_status":
            v["id"] = 0  # the first battery only (others: not_used)
            v["voltages"] = [rng.randint(0, 65534)] + [
                65535 if rng.random() < 0.3 else rng.randint(0, 65534) for _ in range(9)]
            volts = 0.0
            for mv in v["voltages"]:  # cell voltages summed in order, 65535 unused
                if mv != 65535:
                    volts += mv * 1e-3
        else:
            v["voltage_battery"] = rng.randint(1, 65534)  # 0 and 65535: no monitor (not_used)
            volts = v["voltage_battery"] * 1e-3
        c, r = v["current_battery"], v["battery_remaining"]
        exp = ["battery", cls.id, volts, -1.0 if c < 0 else c * 0.01, -1.0 if r < 0 else r * 0.01,
               int(kind == "sys_status")]
    elif kind == "timesync":
        exp = ["timesync", v["tc1"], v["ts1"]]
    else:
        exp = ["ack", v["command"], v["result"]]
    return cls(**v), exp


READ_KINDS = ["heartbeat", "attitude_quaternion", "attitude", "highres_imu", "scaled_imu",
              "distance_sensor", "battery_status", "sys_status", "timesync", "command_ack"]


def token(x):
    return x.hex() if isinstance(x, float) else str(x)


def encode_read(seed, count, frames_path, expected_path):
    rng = random.Random(seed)
    kinds = [k for k in READ_KINDS for _ in range(count)]
    rng.shuffle(kinds)
    mav = mavlink.MAVLink(None, srcSystem=SYSID, srcComponent=COMPID)
    with open(frames_path, "wb") as fb, open(expected_path, "w") as fe:
        for kind in kinds:
            msg, exp = make_read_frame(rng, kind)
            fb.write(msg.pack(mav))
            mav.seq = (mav.seq + 1) % 256
            fe.write(" ".join(token(x) for x in exp) + "\n")
    print("wrote %d frames" % len(kinds))
    return 0


# -------------------------------------------------------------------------------- encode-corrupt

def encode_corrupt(out_dir):
    rng = random.Random(7)
    mav = mavlink.MAVLink(None, srcSystem=SYSID, srcComponent=COMPID)

    def frame(kind="attitude_quaternion", **kw):
        msg, _ = make_read_frame(rng, kind)
        b = bytearray(msg.pack(mav, **kw))
        mav.seq = (mav.seq + 1) % 256
        return b

    def clean_tail_frame():
        # A frame with no start byte (0xFD, or MAVLink 1's 0xFE) after its own, so that a parser
        # that lost sync in it
        # resynchronises exactly at the next frame.
        while True:
            mav.seq = (mav.seq + 1) % 256  # a skipped number; the parser counts a gap only
            b = frame("command_ack")
            if 0xFD not in b[1:] and 0xFE not in b[1:]:
                return b

    cases = []

    def case(name, data, delivered, bad_crc=0, unknown_id=0, out_of_sequence=0, mavlink1=0):
        with open("%s/%s.bin" % (out_dir, name), "wb") as f:
            f.write(bytes(data))
        cases.append("%s %d %d %d %d %d" % (name, delivered, bad_crc, unknown_id,
                                            out_of_sequence, mavlink1))

    a, b, c = frame(), frame(), frame()
    b[10 + rng.randrange(b[1])] ^= 0x10  # one payload bit
    case("flipped_payload_byte", a + b + c, 2, bad_crc=1)
    a, b, c = frame(), frame(), frame()
    b[-1] ^= 0xFF  # the CRC's high byte
    case("flipped_crc_byte", a + b + c, 2, bad_crc=1)
    a, b = frame(), frame()
    b[2] ^= 0x01  # a header byte (incompat_flags: a signature is now expected)
    case("flipped_header_byte", a + b + clean_tail_frame() + frame(), 2, bad_crc=1)
    # Truncated: the parser takes the missing bytes from the next frame (which is lost with it)
    # and resynchronises at the one after.
    a, b = frame(), frame()
    case("truncated", a + b[:-5] + clean_tail_frame() + frame(), 2, bad_crc=1)
    # A message id of no dialect (0xABCDEF), its CRC computed without a CRC_EXTRA.
    a = frame()
    body = bytearray([0xFD, 4, 0, 0, mav.seq, SYSID, COMPID, 0xEF, 0xCD, 0xAB, 1, 2, 3, 4])
    crc = mavlink.x25crc(body[1:]).crc
    mav.seq = (mav.seq + 1) % 256
    case("unknown_id", a + body + struct.pack("<H", crc ^ 0x5A5A) + frame(), 2, unknown_id=1)
    a, b = frame(), frame()
    case("repeated_frame", a + a + b, 2, out_of_sequence=1)
    case("mavlink1_frame", frame("sys_status", force_mavlink1=True), 1, mavlink1=1)
    with open("%s/cases.txt" % out_dir, "w") as f:
        f.write("\n".join(cases) + "\n")
    print("wrote %d cases" % len(cases))
    return 0


def main(argv):
    if len(argv) == 4 and argv[1] == "check-sent":
        return check_sent(argv[2], argv[3])
    if len(argv) == 6 and argv[1] == "encode-read":
        return encode_read(int(argv[2]), int(argv[3]), argv[4], argv[5])
    if len(argv) == 3 and argv[1] == "encode-corrupt":
        return encode_corrupt(argv[2])
    sys.stderr.write(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
