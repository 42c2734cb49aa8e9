#!/usr/bin/python3
"""Writes the seed corpora of the fuzz targets under corpus/<target>/ (the bag target's seeds
come from make_bag_seeds, a rosbag C++ program: make fuzz-seeds):
  mikrokopter_stream_decoder  frames from an independent encoder of the MikroKopter format
                              (not the C++ one), so the seeds also cross-check it;
  tracker_image               headers in fuzz_tracker_image.cpp's layout: drawn poles the
                              bootstrap finds, raw and odd-sized images, every encoding;
  config_yaml                 the repository's config/*.yaml and calibrations, one selector byte
                              in front (see fuzz_config_yaml.cpp);
  mavlink_stream_parser       frames from pymavlink (the independent encoder of the pinned
                              release, not the C++ one), one parameter byte in front (see
                              fuzz_mavlink_stream_parser.cpp)."""
import os
import random
import struct


def encode(addr, cmd, payload):
    body = bytearray(b"#" + bytes([ord("a") + addr]) + cmd.encode())
    p = bytes(payload) + b"\0" * ((-len(payload)) % 3)
    for i in range(0, len(p), 3):
        a, b, c = p[i], p[i + 1], p[i + 2]
        for v in (a >> 2, ((a & 3) << 4) | (b >> 4), ((b & 15) << 2) | (c >> 6), c & 63):
            body.append(ord("=") + v)
    crc = sum(body) % 4096
    body += bytes([ord("=") + crc // 64, ord("=") + crc % 64, ord("\r")])
    return bytes(body)


def debug(tag):
    return encode(1, "D", struct.pack("<2B32h", 0, 0, tag, *range(31)))


here = os.path.dirname(os.path.abspath(__file__))
out = os.path.join(here, "corpus", "mikrokopter_stream_decoder")
os.makedirs(out, exist_ok=True)
rng = random.Random(1)
seeds = {
    "debug_frame": debug(100),
    "two_debug_frames": debug(1) + debug(2),
    "version_reply": encode(1, "V", bytes([0, 84, 11, 0, 2, 0, 0, 0, 0, 0])),
    "label_reply": encode(1, "A", bytes([5]) + b"Height Value    "),
    "confirm": encode(1, "B", bytes([7])),
    "extern_control": encode(1, "b", bytes([0, 0, 0, 6, 253, 0, 128, 0, 0, 0, 1])),
    "bad_crc": debug(3)[:-2] + b"==\r" + debug(4),
    "truncated": debug(5)[:40] + debug(6),
    "garbage_between": bytes(rng.randrange(256) for _ in range(50)).replace(b"#", b"x") + debug(7),
    "crlf": debug(8).replace(b"\r", b"\r\n") + debug(9),
    "oversize": b"#bD" + b"=" * 300 + b"\r" + debug(10),
    "empty_frame": b"#\r#b\r#bD\r" + debug(11),
}
for name, data in seeds.items():
    with open(os.path.join(out, name), "wb") as f:
        f.write(data)
print("wrote %d seeds to %s" % (len(seeds), out))


# ---- tracker_image: fuzz_tracker_image.cpp's header, little-endian, then the content.
def image_seed(mode=0, enc=0, width=320, height=240, step_mode=0, step_extra=0, size_mode=0,
               size_extra=0, fourcc=0, camera=(270.0, 270.0, 160.0, 120.0, 320, 240),
               diameter=None, drawn=1, beta_left=140.0, pole_width=40.0, tan_alpha=0.0,
               background=200, pole=40, pred=(0, 0), shifts=(0, 1, 2, -1), content=b""):
    b = struct.pack("<BB", mode, enc)
    b += struct.pack("<HBHB", width, 0, height, 0)
    b += struct.pack("<BI", step_mode, step_extra)
    b += struct.pack("<BH", size_mode, size_extra)
    b += struct.pack("<BB", 0, fourcc)
    b += struct.pack("<4d2h", *camera)
    b += struct.pack("<Bd", 0 if diameter is None else 1, diameter or 0.0)
    b += struct.pack("<BhHbBB", drawn, int(beta_left * 10), int(pole_width * 10),
                     int(tan_alpha * 200), background, pole)
    for _ in range(8):
        b += struct.pack("<bbdd", pred[0], pred[1], float("nan"), 1e300)
    b += struct.pack("<4b", *shifts)
    return b + content


out = os.path.join(here, "corpus", "tracker_image")
os.makedirs(out, exist_ok=True)
TRACK = 2 << 6  # three frames after the first
image_seeds = {
    "pole_mono8": image_seed(),
    "pole_mono8_tracked": image_seed(mode=TRACK),
    "pole_predicted": image_seed(mode=TRACK | (1 << 4), pred=(3, 5)),
    "pole_predicted_raw": image_seed(mode=TRACK | (2 << 4)),
    "pole_tilted_noise": image_seed(mode=TRACK, tan_alpha=0.2, content=bytes(range(256)) * 2),
    "pole_bright": image_seed(background=30, pole=220, beta_left=100.0, pole_width=80.0),
    "pole_bgr8": image_seed(enc=2),
    "pole_mono16": image_seed(enc=1),
    "pole_yuv422": image_seed(enc=13),
    "pole_v4l2_yuyv": image_seed(mode=1 | TRACK, fourcc=0),
    "pole_v4l2_grey_stride": image_seed(mode=1, fourcc=1, step_mode=1, step_extra=16),
    "pole_visp": image_seed(mode=(1 << 3) | TRACK),
    "camera_from_image_640": image_seed(mode=1 << 1, width=640, height=480, beta_left=280.0,
                                        pole_width=80.0),
    "empty_0x0": image_seed(width=0, height=0),
    "one_row": image_seed(mode=1 << 1, width=320, height=1),
    "one_column": image_seed(mode=1 << 1, width=1, height=240),
    "wide_strip": image_seed(mode=1 << 1, width=65535, height=4),
    "raw_content": image_seed(drawn=0, content=bytes(rng.randrange(256) for _ in range(600))),
    "short_data": image_seed(size_mode=1, size_extra=1000),
    "odd_step": image_seed(step_mode=2, step_extra=7),
    "bad_encoding": image_seed(enc=19) ,
    "float_image": image_seed(enc=11, drawn=0, content=struct.pack("<4f", float("nan"),
                                                                   float("inf"), -1.0, 1e30)),
    "camera_given_bad": image_seed(mode=2 << 1, camera=(float("nan"), -1.0, 1e308, -5.0, 0, -1)),
}
for name, data in image_seeds.items():
    with open(os.path.join(out, name), "wb") as f:
        f.write(data)
print("wrote %d seeds to %s" % (len(image_seeds), out))

# ---- config_yaml: selector byte + the repository's own files (and a few INI calibrations).
out = os.path.join(here, "corpus", "config_yaml")
os.makedirs(out, exist_ok=True)
config = os.path.join(here, "..", "..", "config")
yaml_seeds = {
    "calibration_320x240": (0, "camera_ps3eye_320x240.yaml"),
    "calibration_640x480": (0, "camera_ps3eye_640x480.yaml"),
    "pole_tracker": (2, "pole_tracker.yaml"),
    "horizontal_ekf": (3, "horizontal_ekf.yaml"),
    "altitude_kf": (4, "altitude_kf.yaml"),
}
count = 0
for name, (selector, path) in yaml_seeds.items():
    with open(os.path.join(config, path), "rb") as f:
        text = f.read()
    with open(os.path.join(out, name), "wb") as f:
        f.write(bytes([selector]) + text)
    count += 1
# Mode 5: the three files at once, NUL-separated, as evaluation::loadReplayConfig reads them.
parts = []
for path in ("pole_tracker.yaml", "horizontal_ekf.yaml", "altitude_kf.yaml"):
    with open(os.path.join(config, path), "rb") as f:
        parts.append(f.read())
with open(os.path.join(out, "replay_config"), "wb") as f:
    f.write(b"\x05" + b"\0".join(parts))
count += 1
ini = b"""# Camera intrinsics

[image]

width
320

height
240

[ps3eye]

camera matrix
270.0 0.0 160.0
0.0 270.0 120.0
0.0 0.0 1.0

distortion
0.0 0.0 0.0 0.0 0.0

rectification
1.0 0.0 0.0
0.0 1.0 0.0
0.0 0.0 1.0

projection
270.0 0.0 160.0 0.0
0.0 270.0 120.0 0.0
0.0 0.0 1.0 0.0
"""
extra = {
    "calibration_ini": b"\x01" + ini,
    "calibration_bad_rows": b"\x00image_width: 320\nimage_height: 240\ncamera_name: x\n"
                            b"camera_matrix: {rows: 2, cols: 3, data: [1, 2]}\n",
    "tracker_types": b"\x02camera: {fx: abc, width: 1.5}\nsamples_per_line: [1, 2]\n",
    "ekf_negative": b"\x03accel_noise_density: -1\npole_diameter_m: 0\ngate_probability: 1.5\n",
    "altitude_nan": b"\x04sonar_sigma_m: .nan\ngravity_mps2: .inf\n",
}
for name, data in extra.items():
    with open(os.path.join(out, name), "wb") as f:
        f.write(data)
    count += 1
print("wrote %d seeds to %s" % (count, out))


# ---- mavlink_stream_parser: what an autopilot sends, encoded by pymavlink.
from pymavlink.dialects.v20 import ardupilotmega as mavlink2  # noqa: E402


class _Sink:
    def write(self, b):
        pass


def mav(sysid=1, compid=1, seq=0, v1=False):
    m = mavlink2.MAVLink(_Sink(), srcSystem=sysid, srcComponent=compid)
    m.seq = seq
    if v1:
        m.WIRE_PROTOCOL_VERSION = "1.0"
    return m


def autopilot_frames(m):
    return [
        m.heartbeat_encode(2, 12, 0x81, 6 << 16, 4, 3).pack(m),
        m.attitude_quaternion_encode(1000, 0.92388, 0.0, 0.0, 0.38268, 0.01, -0.02, 0.3).pack(m),
        m.attitude_encode(1010, 0.1, -0.05, 1.57, 0.01, 0.02, 0.03).pack(m),
        m.highres_imu_encode(1020000, 0.1, -0.2, -9.81, 0.01, 0.02, -0.03, 0, 0, 0, 0, 0, 0, 0,
                             0x3f).pack(m),
        m.scaled_imu_encode(1030, 10, -20, -1000, 10, 20, -30, 0, 0, 0).pack(m),
        m.distance_sensor_encode(1040, 20, 400, 120, 0, 0, 25, 0).pack(m),
        m.battery_status_encode(0, 0, 0, 2500, [3900, 3900, 3900, 65535, 65535, 65535, 65535,
                                                65535, 65535, 65535], -1, -1, -1, 80).pack(m),
        m.timesync_encode(123456789, 987654321).pack(m),
        m.command_ack_encode(176, 0).pack(m),
    ]


out = os.path.join(here, "corpus", "mavlink_stream_parser")
os.makedirs(out, exist_ok=True)
frames = autopilot_frames(mav())
stream = b"".join(frames)
corrupt = bytearray(frames[1])
corrupt[12] ^= 0x40
rng = random.Random(2)
seeds = {
    "autopilot_stream": b"\x10" + stream,
    "other_autopilot": b"\x90" + stream,
    "mavlink1": b"\x10" + b"".join(autopilot_frames(mav(v1=True))),
    "corrupted_byte": b"\x10" + bytes(corrupt) + frames[2],
    "repeated_and_gap": b"\x10" + frames[0] + frames[0] + b"".join(autopilot_frames(mav(seq=40))),
    "restarted_sequence": b"\x10" + b"".join(autopilot_frames(mav(seq=200))) + stream,
    "ground_station": b"\x10" + mav(255, 190).heartbeat_encode(6, 8, 0, 0, 0, 3).pack(mav(255, 190))
                      + stream,
    "garbage_between": b"\x10" + bytes(rng.randrange(256) for _ in range(60)) + stream,
    "truncated": b"\x10" + frames[3][:20] + frames[4],
    "nan_imu": b"\x10" + mav().highres_imu_encode(1, float("nan"), 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                                                     0, 0, 0x3f).pack(mav()),
}
for k, f in enumerate(frames):
    seeds["frame_%d" % k] = b"\x10" + f
for name, data in seeds.items():
    with open(os.path.join(out, name), "wb") as f:
        f.write(data)
print("wrote %d seeds to %s" % (len(seeds), out))
