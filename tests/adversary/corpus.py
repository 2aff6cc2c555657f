"""Adversarial corpus for the `mearm` CLI and `mearm-view`.

Each case is a dict (built with `add()`):

  id       unique name
  kind     the input/fault family (the runner tallies by it)
  setup    actions run in a fresh temp dir before the first step (see ACTIONS)
  steps    commands run in order; a one-command case gives argv/expect/... directly
  slow     True for the few long cases (killed campaigns ...): `run_corpus.py --fast` skips them
  timeout  wall limit of each step (s); default: the runner's --timeout

A step:
  argv     ['mearm', ...] or ['mearm-view', ...]; '{fw}' is the firmware ELF,
           '{fx:NAME}' a fixture's folder, '{repo}' the source tree (models/, scenes/),
           '{dir}' the case's temp dir
  expect   'error' (bad input: exit 2 and one clear stderr line with the token),
           'fail' (the run cannot succeed: exit 1 and one clear line),
           'error|fail' (either code, one clear line: full disks, broken firmware),
           'ok' (exit 0), 'error|ok' (a refusal with one clear line, or a success whose
           outputs pass the checks: where the spec allows either),
           'killed' (the runner kills it: judged by its checks only)
  token    a string, or a list of strings that must all be in the line (case-insensitive)
  any      a list of strings of which at least one must be in the line
  preserve paths (files or folders) whose bytes must be unchanged by this step
  keep_or_whole  [(path, validator)]: unchanged, or a complete valid new result
  checks   extra checks after the step (see CHECKS in run_corpus.py)
  kill     {'when': trigger, 'sig': 'KILL'|'INT'|'TERM', 'target': 'group'|'parent',
            'grace': s, 'orphans': bool}
  bg/join  'bg': NAME starts the step and goes on once its 'ready' trigger fires;
           {'join': NAME, ...} waits for it and judges it
  do       an action (as in setup) run between steps
  stdout   a file to send stdout to (e.g. /dev/full)

Triggers: {'stdout_re': REGEX, 'count': N} | {'stderr_re': REGEX} |
          {'file_lines': [PATH, N]} | {'file': PATH}, with 'or_after': S (fallback).

The expectations are the hardened spec's, not what any build does today:
exit 2 + one line naming the option / file:line: field for bad input, exit 1 only
for a run that did not succeed, no crash, no hang, atomic outputs, journals of
running trials, refusal of --out folders holding anything but the same command's
results, campaigns that resume safely and whose workers die with their parent.
"""

import json
import random
import struct
import zlib
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
MODELS = REPO / "models" / "mearm"
SCENES = REPO / "scenes"

CASES = []
_IDS = set()


def add(id, kind, argv=None, expect=None, token=None, any=None, setup=(), preserve=(), keep_or_whole=(),
        checks=(), slow=False, steps=None, timeout=None, stdout=None, note="", xvfb=True):
    assert id not in _IDS, id
    _IDS.add(id)
    if steps is None:
        assert argv is not None and expect is not None, id
        steps = [dict(argv=list(argv), expect=expect, token=token, any=any, preserve=list(preserve),
                      keep_or_whole=list(keep_or_whole), checks=list(checks), stdout=stdout)]
    CASES.append(dict(id=id, kind=kind, setup=list(setup), steps=steps, slow=slow, timeout=timeout, note=note, xvfb=xvfb))


def step(argv, expect, token=None, any=None, preserve=(), keep_or_whole=(), checks=(), kill=None, bg=None,
         ready=None, stdout=None):
    return dict(argv=list(argv), expect=expect, token=token, any=any, preserve=list(preserve),
                keep_or_whole=list(keep_or_whole), checks=list(checks), kill=kill, bg=bg, ready=ready, stdout=stdout)


# ---------------------------------------------------------------- file contents

def shipped(name):
    return (MODELS / name).read_text()


def mutate(text, *pairs, count=1):
    """Replaces each (old, new) once; fails loudly when `old` is not there (the corpus is stale)."""
    for old, new in pairs:
        if old not in text:
            raise ValueError("corpus: %r not found" % old)
        text = text.replace(old, new, count)
    return text


def png(w, h, rgb=(128, 128, 128), gray=False, bit16=False, pattern=None):
    """A PNG, pure Python. pattern(x, y) -> (r, g, b) or gray value, or None for a solid colour."""
    channels = 1 if gray else 3
    depth = 16 if bit16 else 8
    ctype = 0 if gray else 2
    raw = bytearray()
    for y in range(h):
        raw.append(0)
        if pattern is None:
            px = bytes([rgb[0]]) if gray else bytes(rgb)
            if bit16:
                px = b"".join(bytes([c, 0]) for c in px)
            raw += px * w
        else:
            for x in range(w):
                v = pattern(x, y)
                v = (v,) if gray else v
                for c in v:
                    raw += bytes([c, 0]) if bit16 else bytes([c])

    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", w, h, depth, ctype, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(bytes(raw), 6)) + chunk(b"IEND", b"")


def png_bomb(side=16384):
    """A valid greyscale PNG of side x side zeros (about 270 MB decoded, a few hundred KB on disk)."""
    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    comp = zlib.compressobj(9)
    row = b"\x00" * (side + 1)
    data = bytearray()
    for _ in range(side):
        data += comp.compress(row)
    data += comp.flush()
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", side, side, 8, 0, 0, 0, 0)) + \
        chunk(b"IDAT", bytes(data)) + chunk(b"IEND", b"")


def png_header_only(w, h):
    """An IHDR claiming w x h and then nothing."""
    ihdr = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + struct.pack(">I", 13) + b"IHDR" + ihdr + struct.pack(">I", zlib.crc32(b"IHDR" + ihdr))


_BOARDS = {}


def chessboard(w=640, h=480, sq=40):
    if (w, h, sq) not in _BOARDS:
        _BOARDS[(w, h, sq)] = _chessboard(w, h, sq)
    return _BOARDS[(w, h, sq)]


def _chessboard(w, h, sq):
    return png(w, h, gray=True, pattern=lambda x, y: 255 if ((x // sq) + (y // sq)) % 2 else 0)


GARBAGE = bytes(random.Random(7).randrange(256) for _ in range(4096))
SMALL_PNG = png(8, 8, (200, 30, 30))
FRAME_320 = png(320, 240, (120, 120, 120))
GRAY_640 = png(640, 480, (100,), gray=True)
BLANK_640 = png(640, 480, (150, 150, 150))
ONE = {"objects": [{"color": "red", "x_cm": 2.0, "y_cm": 45.0}]}
ONE_JSON = json.dumps(ONE)

ARM = shipped("arm.yaml")
ERRORS = shipped("errors.yaml")
SERVOS = shipped("servos.yaml")
SERVO_CAL = shipped("servo_calibration.yaml")
PAPER12_JSON = (SCENES / "paper12.json").read_text()
PAPER12_XML = (SCENES / "paper12.xml").read_text()
TABLE6 = (SCENES / "table6_routes.csv").read_text()

CAL = """# a camera calibration
width_px: 640
height_px: 480
fx_px: 831.5
fy_px: 831.5
cx_px: 319.5
cy_px: 239.5
distortion: [0, 0, 0, 0, 0]
position_cm: [-0.5, 44, 52]
look_down: true
"""

PROFILE = """name: my
median_kernel_px: 3
min_area_px: 100
roi_px: [88, 0, 552, 480]
classes:
  - {name: red, hue_deg: [[0, 18], [330, 360]], s_min: 0.4, s_max: 1.0, v_min: 0.08, v_max: 1.0}
  - {name: green, hue_deg: [[75, 165]], s_min: 0.4, v_min: 0.08}
  - {name: blue, hue_deg: [[190, 255]], s_min: 0.4, v_min: 0.08}
"""

TRIAL = """scene: ""
layout: one.json
seed: 1
trial: 0
backend: sim
arm_config: ""
servo_file: ""
servo_profile: ""
errors_file: ""
errors: nominal
detection: default
calibration: ""
sleep: true
firmware: ""
servo_calibration: ""
port: ""
camera: ""
record_frames: ""
"""

BATCH = "name,x_cm,y_cm,z_cm\nM1,-10.99,49.70,12.73\nM2,-0.75,53.72,12.73\n"

def user_files(d):
    """A folder of a user's own files, nothing from mearm."""
    return [("write", d + "/notes.txt", "my notes, not a mearm result\n"), ("write", d + "/photo.jpg", GARBAGE[:1000])]


def w(path, content):
    return ("write", path, content)


def layout(objs, **extra):
    d = {"objects": objs}
    d.update(extra)
    return json.dumps(d)


def _many(n, seed, spread):
    r = random.Random(seed)
    cols = ["red", "green", "blue"]
    if spread:  # a grid, 1.2 cm apart: overlapping and running off the table
        return lambda: layout([{"color": cols[i % 3], "x_cm": -60 + 1.2 * (i % 100), "y_cm": -20 + 1.0 * (i // 100)}
                               for i in range(n)])
    return lambda: layout([{"color": cols[i % 3], "x_cm": round(r.uniform(-11, 17), 3),
                            "y_cm": round(r.uniform(32, 57), 3)} for i in range(n)])


# What each file kind looks like when it is not what it should be.
def bad_file_variants(name, good_text):
    """(suffix, setup-actions, note): missing, a folder, empty, truncated, binary, a PNG, the wrong kind."""
    half = good_text[: max(1, len(good_text) // 2)]
    # Cut inside a value (after the last "{" before the middle): a cut in a comment or at a line's
    # end can leave a whole, valid file (a servos.yaml with its first profiles complete), which no
    # reader can tell from one written so.
    if half.rfind("{") > 0:
        half = half[: half.rfind("{") + 1]
    other = ERRORS if not name.endswith(".json") else ARM
    wrong_kind = ONE_JSON if not name.endswith(".json") else ARM
    return [
        ("missing", []),
        ("dir", [("mkdir", name)]),
        ("empty", [w(name, "")]),
        ("truncated", [w(name, half)]),
        ("binary", [w(name, GARBAGE)]),
        ("png", [w(name, SMALL_PNG)]),
        ("wrongkind", [w(name, wrong_kind if name.endswith((".yaml", ".yml")) else other)]),
    ]


# ======================================================================= fk
for v, label in [("nan", "nan"), ("inf", "inf"), ("-inf", "neginf"), ("1e309", "1e309"), ("", "empty"),
                 ("abc", "word"), ("12deg", "unit")]:
    add("fk-angle-" + label, "cli-number", ["mearm", "fk", v, "93", "-132"], "error", any=["angles", "theta", "fk"])
add("fk-two-angles", "cli-parse", ["mearm", "fk", "120", "93"], "error", any=["angles", "3"])
add("fk-four-angles", "cli-parse", ["mearm", "fk", "120", "93", "-132", "5"], "error", any=["angles", "5"])
add("fk-third-nan", "cli-number", ["mearm", "fk", "120", "93", "nan"], "error", any=["angles", "theta"])
add("fk-ok", "ok", ["mearm", "fk", "120", "93", "-132", "--json"], "ok", checks=[("json_stdout",)])
add("fk-ok-outside-limits", "ok", ["mearm", "fk", "0", "0", "0", "--frames"], "ok")
add("fk-stdout-full", "disk-full", ["mearm", "fk", "120", "93", "-132", "--json"], "error|fail",
    any=["stdout", "standard output", "write"], stdout="/dev/full")

# ======================================================================= cli parse
add("cli-no-command", "cli-parse", ["mearm"], "error", any=["command", "subcommand"])
add("cli-unknown-command", "cli-parse", ["mearm", "frobnicate"], "error", token="frobnicate")
add("cli-unknown-option", "cli-parse", ["mearm", "fk", "--bogus", "1", "2", "3"], "error", token="--bogus")
add("cli-config-no-value", "cli-parse", ["mearm", "--config"], "error", token="--config")
add("cli-sort-seed-no-value", "cli-parse", ["mearm", "sort", "--seed"], "error", token="--seed")
add("cli-render-no-out", "cli-parse", ["mearm", "render"], "error", token="--out")
add("cli-detect-no-image", "cli-parse", ["mearm", "detect"], "error", token="image")
add("cli-report-no-dir", "cli-parse", ["mearm", "report"], "error", token="dir")
add("cli-flag-with-value", "cli-parse", ["mearm", "montecarlo", "--resume=maybe", "--trials", "1"], "error",
    token="--resume")
add("cli-ik-from-two", "cli-parse", ["mearm", "ik", "8", "46", "12.73", "--from", "1", "2"], "error", token="--from")

# ======================================================================= ik
for v, label in [("nan", "nan"), ("inf", "inf"), ("-inf", "neginf"), ("1e309", "1e309"), ("", "empty"),
                 ("abc", "word")]:
    add("ik-target-" + label, "cli-number", ["mearm", "ik", v, "46", "12.73"], "error", any=["target", "ik"])
    add("ik-from-" + label, "cli-number", ["mearm", "ik", "8", "46", "12.73", "--from", "120", v, "-132"], "error",
        token="--from")
for v, label in [("0", "zero"), ("-1", "neg"), ("nan", "nan"), ("inf", "inf"), ("1e309", "1e309"), ("11", "above"),
                 ("", "empty"), ("abc", "word")]:
    add("ik-tol-" + label, "cli-number", ["mearm", "ik", "8", "46", "12.73", "--tolerance-cm", v], "error",
        token="--tolerance-cm")
add("ik-tol-tiny", "cli-number", ["mearm", "ik", "8", "46", "12.73", "--tolerance-cm", "1e-300"], "error|fail",
    any=["--tolerance-cm", "iteration_cap", "converge"], note="inside the documented (0, 10] but below any precision")
add("ik-from-outside-limits", "cli-number", ["mearm", "ik", "8", "46", "12.73", "--from", "0", "0", "0"], "error",
    token="--from")
add("ik-solver-bogus", "cli-string", ["mearm", "ik", "8", "46", "12.73", "--solver", "newton"], "error", token="--solver")
add("ik-solver-empty", "cli-string", ["mearm", "ik", "8", "46", "12.73", "--solver", ""], "error", token="--solver")
add("ik-chain-no-batch", "cli-parse", ["mearm", "ik", "8", "46", "12.73", "--chain"], "error", token="--chain")
add("ik-target-and-batch", "cli-parse", ["mearm", "ik", "8", "46", "12.73", "--batch", "my_batch.csv"], "error",
    token="--batch", setup=[w("my_batch.csv", BATCH)])
add("ik-neither", "cli-parse", ["mearm", "ik"], "error", any=["target", "--batch"])
add("ik-outside-box", "fail", ["mearm", "ik", "100", "46", "12"], "fail", any=["outside", "box"])
add("ik-ok", "ok", ["mearm", "ik", "-10.99", "49.70", "12.73", "--json"], "ok", checks=[("json_stdout",)])
add("ik-ok-path", "ok", ["mearm", "ik", "8", "46", "12.73", "--path", "path.csv"], "ok", checks=[("valid", "path.csv", "csv")])
add("ik-ok-batch-chain", "ok", ["mearm", "ik", "--batch", "t6.csv", "--chain"], "ok", setup=[w("t6.csv", TABLE6)])
add("ik-batch-10000-rows", "csv-batch", ["mearm", "ik", "--batch", "big.csv"], "ok",
    setup=[w("big.csv", "name,x_cm,y_cm,z_cm\n" + "".join("P%d,%.2f,%.2f,12.73\n" % (i, -10 + (i % 200) * 0.1, 40 + (i // 200) * 0.2)
                                                        for i in range(10000)))])
add("ik-batch-crlf", "csv-batch", ["mearm", "ik", "--batch", "crlf.csv"], "error|ok", token="crlf.csv", setup=[w("crlf.csv", BATCH.replace("\n", "\r\n"))])
# --path outputs
add("ik-path-missing-parent", "out-path", ["mearm", "ik", "8", "46", "12.73", "--path", "no/such/dir/p.csv"], "error|ok",
    any=["--path", "no/such/dir"], checks=[("absent_or_valid", "no/such/dir/p.csv", "csv")])
add("ik-path-onto-dir", "out-path", ["mearm", "ik", "8", "46", "12.73", "--path", "pdir"], "error", any=["--path", "pdir"],
    setup=[("mkdir", "pdir")], preserve=["pdir"])
add("ik-path-readonly", "out-path", ["mearm", "ik", "8", "46", "12.73", "--path", "ro/p.csv"], "error",
    any=["--path", "ro/p.csv"], setup=[("tmpfs", "ro", {"ro": True})])
add("ik-path-full-disk", "disk-full", ["mearm", "ik", "--batch", "t6.csv", "--chain", "--path", "full/p.csv"], "error|fail",
    any=["--path", "full/p.csv"], setup=[w("t6.csv", TABLE6), ("tmpfs", "full", {"fill": True})],
    checks=[("absent_or_valid", "full/p.csv", "csv")])
add("ik-path-full-disk-partial", "disk-full", ["mearm", "ik", "--batch", "big.csv", "--path", "full/p.csv"], "error|fail",
    any=["--path", "full/p.csv"],
    setup=[w("big.csv", "name,x_cm,y_cm,z_cm\n" + "".join("P%d,%.2f,46,12.73\n" % (i, -8 + i * 0.01) for i in range(400))),
           ("tmpfs", "full", {})],
    checks=[("absent_or_valid", "full/p.csv", "csv")])
add("ik-path-preserved-on-bad-input", "preserve", ["mearm", "ik", "nan", "46", "12.73", "--path", "p.csv"], "error",
    any=["target", "ik"], setup=[w("p.csv", "earlier,path\n1,2\n")], keep_or_whole=[("p.csv", "csv")])
add("ik-stdout-full", "disk-full", ["mearm", "ik", "--batch", "t6.csv", "--chain", "--json"], "error|fail",
    any=["stdout", "standard output", "write"], setup=[w("t6.csv", TABLE6)], stdout="/dev/full")

# --batch files
for suffix, acts in bad_file_variants("my_batch.csv", BATCH):
    if suffix == "truncated":
        continue
    add("ik-batch-" + suffix, "file-" + suffix, ["mearm", "ik", "--batch", "my_batch.csv"], "error", token="my_batch.csv", setup=acts)
for label, text in [
        ("header-only", "name,x_cm,y_cm,z_cm\n"),
        ("nan", "name,x_cm,y_cm,z_cm\nM1,nan,49.7,12.73\n"),
        ("inf", "name,x_cm,y_cm,z_cm\nM1,-10,inf,12.73\n"),
        ("1e309", "name,x_cm,y_cm,z_cm\nM1,-10,49.7,1e309\n"),
        ("empty-cell", "name,x_cm,y_cm,z_cm\nM1,,49.7,12.73\n"),
        ("few-columns", "name,x_cm,y_cm,z_cm\nM1,-10.99,49.7\n"),
        ("many-columns", "name,x_cm,y_cm,z_cm\nM1,-10.99,49.7,12.73,5\n"),
        ("word", "name,x_cm,y_cm,z_cm\nM1,abc,49.7,12.73\n"),
        ("trailing-junk", "name,x_cm,y_cm,z_cm\nM1,-10.99cm,49.7,12.73\n"),
        ("wrong-header", "a,b,c,d\nM1,-10.99,49.7,12.73\n"),
        ("nul-bytes", "name,x_cm,y_cm,z_cm\nM1,-10.99\x00,49.7,12.73\n"),
        ("second-row-bad", BATCH + "M3,1,2\n")]:
    add("ik-batch-" + label, "csv-batch", ["mearm", "ik", "--batch", "my_batch.csv"], "error", token="my_batch.csv",
        setup=[w("my_batch.csv", text)])
add("ik-batch-fifo", "file-special", ["mearm", "ik", "--batch", "my_batch.csv"], "error", token="my_batch.csv",
    setup=[("fifo", "my_batch.csv")], timeout=5)

# ======================================================================= --config my_arm.yaml
ARM_BAD = [
    ("a-nan", [("{a_cm: 3.0,", "{a_cm: .nan,")], "a_cm"),
    ("a-1e309", [("{a_cm: 22.3,", "{a_cm: 1e309,")], "a_cm"),
    ("a-huge", [("{a_cm: 22.3,", "{a_cm: 1e308,")], "a_cm"),
    ("a-negative", [("{a_cm: 22.3,", "{a_cm: -22.3,")], "a_cm"),
    ("a-zero", [("{a_cm: 31.5,", "{a_cm: 0,")], "a_cm"),
    ("a-word", [("{a_cm: 14.0,", "{a_cm: long,")], "a_cm"),
    ("alpha-nan", [("alpha_deg: 90,", "alpha_deg: .nan,")], "alpha_deg"),
    ("d-1e309", [("d_cm: 17.5,", "d_cm: 1e309,")], "d_cm"),
    ("dh-3-rows", [("  - {a_cm: 14.0, alpha_deg: 0,  d_cm: 0,    theta_offset_deg: 0}\n", "")], "dh"),
    ("dh-5-rows", [("  - {a_cm: 14.0,", "  - {a_cm: 5.0,  alpha_deg: 0,  d_cm: 0,    theta_offset_deg: 0}\n  - {a_cm: 14.0,")], "dh"),
    ("dh-empty", [("dh:\n", "dh: []\nold_dh:\n")], "dh"),
    ("limits-reversed", [("theta1: [20, 160]", "theta1: [160, 20]")], "theta1"),
    ("limits-nan", [("theta2: [30, 150]", "theta2: [.nan, 150]")], "theta2"),
    ("pose-outside", [("initial_pose_deg: [120, 93, -132]", "initial_pose_deg: [0, 93, -132]")], "initial_pose_deg"),
    ("pose-two", [("initial_pose_deg: [120, 93, -132]", "initial_pose_deg: [120, 93]")], "initial_pose_deg"),
    ("box-reversed", [("x: [-40, 40]", "x: [40, -40]")], "x"),
    ("box-nan", [("z: [10, 60]", "z: [.nan, 60]")], "z"),
    ("kp-zero", [("kp: 0.1 ", "kp: 0 ")], "kp"),
    ("kp-nan", [("kp: 0.1 ", "kp: .nan ")], "kp"),
    ("kd-negative", [("kd: 0.01 ", "kd: -1 ")], "kd"),
    ("tol-zero", [("tolerance_cm: 0.032", "tolerance_cm: 0")], "tolerance_cm"),
    ("tol-nan", [("tolerance_cm: 0.032", "tolerance_cm: .nan")], "tolerance_cm"),
    ("iter-zero", [("max_iterations: 300", "max_iterations: 0")], "max_iterations"),
    ("iter-overflow", [("max_iterations: 300", "max_iterations: 1000000000000")], "max_iterations"),
    ("iter-fraction", [("max_iterations: 300", "max_iterations: 2.5")], "max_iterations"),
    ("solver-bogus", [("solver: pdpij ", "solver: newton ")], "solver"),
    ("dls-nan", [("dls_damping: 2.0", "dls_damping: .nan")], "dls_damping"),
    ("step-zero", [("max_step_cm: .inf", "max_step_cm: 0")], "max_step_cm"),
    ("joint-step-zero", [("max_joint_step_deg: 10", "max_joint_step_deg: 0")], "max_joint_step_deg"),
    ("stall-negative", [("stall_iterations: 25", "stall_iterations: -1")], "stall_iterations"),
    ("coupling-nan", [("theta4_offset_deg: 0", "theta4_offset_deg: .nan")], "theta4_offset_deg"),
    ("unknown-top", [("coupling:\n", "bogus_key: 1\ncoupling:\n")], "bogus_key"),
    ("unknown-nested", [("  kd: 0.01 ", "  gain_x: 1\n  kd: 0.01 ")], "gain_x"),
    ("missing-dh", [("dh:\n  - {a_cm: 3.0,  alpha_deg: 90, d_cm: 17.5, theta_offset_deg: 0}\n"
                     "  - {a_cm: 22.3, alpha_deg: 0,  d_cm: 0,    theta_offset_deg: 0}\n"
                     "  - {a_cm: 31.5, alpha_deg: 0,  d_cm: 0,    theta_offset_deg: 0}\n"
                     "  - {a_cm: 14.0, alpha_deg: 0,  d_cm: 0,    theta_offset_deg: 0}\n", "")], "dh"),
    ("duplicate-key", [("  kd: 0.01 ", "  kp: 0.2\n  kd: 0.01 ")], "kp"),
    ("syntax", [("theta1: [20, 160]", "theta1: [20, 160")], "my_arm.yaml"),
    ("tab-indent", [("  kd: 0.01 ", "\tkd: 0.01 ")], "my_arm.yaml"),
]
for label, pairs, field in ARM_BAD:
    add("arm-" + label, "arm-yaml", ["mearm", "--config", "my_arm.yaml", "ik", "-10.99", "49.70", "12.73"], "error",
        token=["my_arm.yaml", field] if field != "my_arm.yaml" else "my_arm.yaml", setup=[w("my_arm.yaml", mutate(ARM, *pairs))])
add("arm-top-list", "arm-yaml", ["mearm", "--config", "my_arm.yaml", "fk", "120", "93", "-132"], "error", token="my_arm.yaml",
    setup=[w("my_arm.yaml", "- 1\n- 2\n")])
add("arm-deep-nesting", "arm-yaml", ["mearm", "--config", "my_arm.yaml", "fk", "120", "93", "-132"], "error", token="my_arm.yaml",
    setup=[w("my_arm.yaml", "dh: " + "[" * 20000 + "]" * 20000 + "\n")])
add("arm-alias-loop", "arm-yaml", ["mearm", "--config", "my_arm.yaml", "fk", "120", "93", "-132"], "error", token="my_arm.yaml",
    setup=[w("my_arm.yaml", mutate(ARM, ("initial_pose_deg: [120, 93, -132]", "initial_pose_deg: &p [120, 93, *p]")))])
for suffix, acts in bad_file_variants("my_arm.yaml", ARM):
    add("arm-file-" + suffix, "file-" + suffix, ["mearm", "--config", "my_arm.yaml", "fk", "120", "93", "-132"], "error",
        token="my_arm.yaml", setup=acts)
add("arm-fifo", "file-special", ["mearm", "--config", "my_arm.yaml", "fk", "120", "93", "-132"], "error", token="my_arm.yaml",
    setup=[("fifo", "my_arm.yaml")], timeout=5)
add("arm-ok-shipped-copy", "ok", ["mearm", "--config", "my_arm.yaml", "ik", "-10.99", "49.70", "12.73"], "ok",
    setup=[w("my_arm.yaml", ARM)])
# --config reaches the other commands too
add("arm-nan-sort", "arm-yaml", ["mearm", "--config", "my_arm.yaml", "sort", "--layout", "one.json", "--out", "sortdir"], "error",
    token=["my_arm.yaml", "a_cm"], setup=[w("one.json", ONE_JSON), w("my_arm.yaml", mutate(ARM, ("{a_cm: 3.0,", "{a_cm: .nan,")))],
    checks=[("absent", "sortdir")])
add("arm-limits-sort", "arm-yaml", ["mearm", "--config", "my_arm.yaml", "sort", "--layout", "one.json", "--out", "sortdir"], "error",
    token=["my_arm.yaml", "theta1"], setup=[w("one.json", ONE_JSON), w("my_arm.yaml", mutate(ARM, ("theta1: [20, 160]", "theta1: [160, 20]")))])
add("arm-nan-montecarlo", "arm-yaml", ["mearm", "--config", "my_arm.yaml", "montecarlo", "--trials", "1", "--out", "mcdir"], "error",
    token=["my_arm.yaml", "a_cm"], setup=[w("my_arm.yaml", mutate(ARM, ("{a_cm: 3.0,", "{a_cm: .nan,")))], checks=[("absent", "mcdir")])
add("arm-missing-report", "file-missing", ["mearm", "--config", "my_arm.yaml", "report", "mcdir"], "error", token="my_arm.yaml",
    setup=[("copy", "{fx:mc3}/mc", "mcdir")], preserve=["mcdir"])
add("arm-nan-render", "arm-yaml", ["mearm", "--config", "my_arm.yaml", "render", "--out", "f.png"], "error",
    token=["my_arm.yaml", "a_cm"], setup=[w("my_arm.yaml", mutate(ARM, ("{a_cm: 3.0,", "{a_cm: .nan,")))], checks=[("absent", "f.png")])

# ======================================================================= render
for v, label in [("nan", "nan"), ("inf", "inf"), ("1e309", "1e309"), ("abc", "word"), ("", "empty")]:
    add("render-pose-" + label, "cli-number", ["mearm", "render", "--pose", v, "93", "-132", "--out", "f.png"], "error",
        token="--pose", checks=[("absent", "f.png")])
add("render-pose-nan-0-0", "cli-number", ["mearm", "render", "--pose", "nan", "0", "0", "--out", "f.png"], "error",
    token="--pose", checks=[("absent", "f.png")])
add("render-pose-outside-limits", "cli-number", ["mearm", "render", "--pose", "0", "0", "0", "--out", "f.png"], "error",
    token="--pose")
add("render-pose-two", "cli-parse", ["mearm", "render", "--pose", "120", "93", "--out", "f.png"], "error", token="--pose")
for v, label in [("-1", "neg"), ("abc", "word"), ("18446744073709551616", "2pow64"), ("1e30", "1e30"), ("", "empty"),
                 ("3.5", "fraction")]:
    add("render-seed-" + label, "seed", ["mearm", "render", "--scene", "random", "--seed", v, "--out", "f.png"], "error",
        token="--seed")
add("render-seed-max-ok", "seed", ["mearm", "render", "--scene", "random", "--seed", "18446744073709551615", "--out", "f.png"],
    "ok", checks=[("valid", "f.png", "png")])
add("render-seed-zero-ok", "seed", ["mearm", "render", "--scene", "random", "--seed", "0", "--out", "f.png"], "ok",
    checks=[("valid", "f.png", "png")])
add("render-scene-unknown-name", "cli-string", ["mearm", "render", "--scene", "paper13", "--out", "f.png"], "error",
    token="paper13")
add("render-scene-empty", "cli-string", ["mearm", "render", "--scene", "", "--out", "f.png"], "error", token="--scene")
for suffix, acts in bad_file_variants("my_scene.xml", PAPER12_XML):
    add("render-mjcf-" + suffix, "file-" + suffix, ["mearm", "render", "--scene", "my_scene.xml", "--out", "f.png"], "error",
        token="my_scene.xml", setup=acts, checks=[("absent", "f.png")])
add("render-mjcf-not-mujoco", "file-wrongkind", ["mearm", "render", "--scene", "my_scene.xml", "--out", "f.png"], "error",
    token="my_scene.xml", setup=[w("my_scene.xml", "<html><body>not a model</body></html>\n")])
add("render-mjcf-missing-include", "file-wrongkind", ["mearm", "render", "--scene", "my_scene.xml", "--out", "f.png"], "error",
    any=["my_scene.xml", "nothere.xml"], setup=[w("my_scene.xml", '<mujoco><include file="nothere.xml"/></mujoco>\n')])
add("render-camera-bogus", "cli-string", ["mearm", "render", "--camera", "ceiling", "--out", "f.png"], "error",
    token="ceiling", checks=[("absent", "f.png")])
add("render-camera-empty", "cli-string", ["mearm", "render", "--camera", "", "--out", "f.png"], "error", token="--camera")
add("render-scene-and-layout", "cli-parse", ["mearm", "render", "--scene", "paper12", "--layout", "one.json", "--out", "f.png"],
    "error", any=["--layout", "--scene"], setup=[w("one.json", ONE_JSON)])
add("render-out-empty", "out-path", ["mearm", "render", "--out", ""], "error", token="--out")
add("render-out-onto-dir", "out-path", ["mearm", "render", "--out", "odir"], "error", any=["--out", "odir"],
    setup=[("mkdir", "odir"), w("odir/keep.txt", "mine\n")], preserve=["odir"])
add("render-out-missing-parent", "out-path", ["mearm", "render", "--out", "no/such/f.png"], "error|ok",
    any=["--out", "no/such"], checks=[("absent_or_valid", "no/such/f.png", "png")])
add("render-out-readonly", "out-path", ["mearm", "render", "--out", "ro/f.png"], "error", any=["--out", "ro/f.png"],
    setup=[("tmpfs", "ro", {"ro": True})])
add("render-out-bad-extension", "out-path", ["mearm", "render", "--out", "f.xyz"], "error", any=["--out", "f.xyz"],
    checks=[("absent", "f.xyz")])
add("render-out-full-disk", "disk-full", ["mearm", "render", "--out", "full/f.png"], "error|fail", any=["--out", "full/f.png"],
    setup=[("tmpfs", "full", {"fill": True})], checks=[("absent_or_valid", "full/f.png", "png")])
add("render-out-small-disk", "disk-full", ["mearm", "render", "--out", "full/f.png"], "error|fail",
    any=["--out", "full/f.png"], setup=[("tmpfs", "full", {"size": "16k"})], checks=[("absent_or_valid", "full/f.png", "png")])
add("render-ids-full-disk", "disk-full", ["mearm", "render", "--out", "f.png", "--ids", "full/ids.png"], "error|fail",
    any=["--ids", "full/ids.png"], setup=[("tmpfs", "full", {"fill": True})],
    checks=[("absent_or_valid", "full/ids.png", "png")])
add("render-truth-full-disk", "disk-full", ["mearm", "render", "--out", "f.png", "--truth", "full/t.json"], "error|fail",
    any=["--truth", "full/t.json"], setup=[("tmpfs", "full", {"fill": True})],
    checks=[("absent_or_valid", "full/t.json", "json")])
add("render-truth-onto-dir", "out-path", ["mearm", "render", "--out", "f.png", "--truth", "tdir"], "error",
    any=["--truth", "tdir"], setup=[("mkdir", "tdir")], checks=[("absent", "f.png")])
add("render-truth-missing-parent", "out-path", ["mearm", "render", "--out", "f.png", "--truth", "no/t.json"], "error|ok",
    any=["--truth", "no/t.json"], checks=[("absent_or_valid", "no/t.json", "json")])
add("render-ids-onto-dir", "out-path", ["mearm", "render", "--out", "f.png", "--ids", "idir"], "error", any=["--ids", "idir"],
    setup=[("mkdir", "idir")], checks=[("absent", "f.png")])
add("render-preserve-on-bad-pose", "preserve", ["mearm", "render", "--pose", "nan", "0", "0", "--out", "f.png"], "error",
    token="--pose", setup=[w("f.png", SMALL_PNG)], keep_or_whole=[("f.png", "png")])
add("render-replace-ok", "ok", ["mearm", "render", "--out", "f.png", "--truth", "my_truth.json", "--ids", "i.png"], "ok",
    setup=[w("f.png", SMALL_PNG)], checks=[("valid", "f.png", "png"), ("valid", "my_truth.json", "json"), ("valid", "i.png", "png")])

# ======================================================================= layout JSON (render --layout mostly)
def render_layout(id, kind, text, expect="error", token="my_layout.json", any=None, checks=(), timeout=None):
    add(id, kind, ["mearm", "render", "--layout", "my_layout.json", "--out", "f.png"], expect, token=token, any=any,
        setup=[w("my_layout.json", text)], checks=list(checks) or ([("absent", "f.png")] if expect == "error" else []),
        timeout=timeout)


for suffix, acts in bad_file_variants("my_layout.json", PAPER12_JSON):
    add("layout-file-" + suffix, "file-" + suffix, ["mearm", "render", "--layout", "my_layout.json", "--out", "f.png"], "error",
        token="my_layout.json", setup=acts, checks=[("absent", "f.png")])
add("layout-fifo", "file-special", ["mearm", "render", "--layout", "my_layout.json", "--out", "f.png"], "error", token="my_layout.json",
    setup=[("fifo", "my_layout.json")], timeout=5)
obj = {"color": "red", "x_cm": 2.0, "y_cm": 45.0}
LAYOUT_BAD = [
    ("top-array", json.dumps([obj]), "my_layout.json"),
    ("objects-number", json.dumps({"objects": 5}), "objects"),
    ("objects-missing", json.dumps({}), "objects"),
    ("color-missing", layout([{"x_cm": 2, "y_cm": 45}]), "color"),
    ("color-unknown", layout([dict(obj, color="purple")]), "purple"),
    ("color-number", layout([dict(obj, color=5)]), "color"),
    ("x-string", layout([dict(obj, x_cm="2")]), "x_cm"),
    ("x-null", layout([dict(obj, x_cm=None)]), "x_cm"),
    ("x-missing", layout([{"color": "red", "y_cm": 45}]), "x_cm"),
    ("x-1e309", '{"objects": [{"color": "red", "x_cm": 1e309, "y_cm": 45}]}', "x_cm"),
    ("x-NaN-literal", '{"objects": [{"color": "red", "x_cm": NaN, "y_cm": 45}]}', "my_layout.json"),
    ("x-huge", layout([dict(obj, x_cm=-1e308)]), "objects[0]"),
    ("x-off-table", layout([dict(obj, x_cm=500)]), "objects[0]"),
    ("y-off-table", layout([dict(obj, y_cm=-100)]), "objects[0]"),
    ("overlap-same-place", layout([obj, dict(obj, color="blue")]), "objects"),
    ("overlap-1.5cm", layout([obj, dict(obj, color="green", x_cm=3.5)]), "objects"),
    ("unknown-top-field", layout([obj], lights=3), "lights"),
    ("unknown-object-field", layout([dict(obj, z_cm=5)]), "z_cm"),
    ("table-rgb-range", layout([obj], table_rgb=[2, 0, 0]), "table_rgb"),
    ("table-rgb-length", layout([obj], table_rgb=[0.5, 0.5]), "table_rgb"),
    ("light-rgb-string", layout([obj], light_rgb="white"), "light_rgb"),
    ("ambient-negative", layout([obj], ambient=-1), "ambient"),
    ("ambient-1e309", '{"objects": [{"color": "red", "x_cm": 2, "y_cm": 45}], "ambient": 1e309}', "ambient"),
    ("deep-nesting", '{"objects": ' + "[" * 100000 + "]" * 100000 + "}", "my_layout.json"),
    ("trailing-garbage", layout([obj]) + " }}}", "my_layout.json"),
]
for label, text, tok in LAYOUT_BAD:
    render_layout("layout-" + label, "layout-json", text, token=["my_layout.json", tok] if tok != "my_layout.json" else "my_layout.json")
render_layout("layout-2000-objects", "layout-json", _many(2000, 1, False), token="my_layout.json", timeout=60)
render_layout("layout-10000-objects", "layout-json", _many(10000, 2, True), token="my_layout.json", timeout=60)
render_layout("layout-0-objects-ok", "layout-json", layout([]), expect="ok", token=None, checks=[("valid", "f.png", "png")])
render_layout("layout-paper12-ok", "ok", PAPER12_JSON, expect="ok", token=None, checks=[("valid", "f.png", "png")])
# the same layouts through the other readers
for cmd_id, argv_fn, extra_setup in [
        ("sort", lambda: ["mearm", "sort", "--layout", "my_layout.json", "--out", "sortdir"], []),
        ("view", lambda: ["mearm-view", "--layout", "my_layout.json", "--frames", "1"], []),
        ("calcam", lambda: ["mearm", "calibrate-camera", "--camera", "frame.png", "--layout", "my_layout.json", "--out", "my_cam.yaml"],
         [("copy", "{fx:frame}/frame.png", "frame.png")]),
        ("detect-truth", lambda: ["mearm", "detect", "frame.png", "--truth", "my_layout.json"],
         [("copy", "{fx:frame}/frame.png", "frame.png")])]:
    for label, text, tok in [("missing", None, "my_layout.json"), ("binary", GARBAGE, "my_layout.json"),
                             ("off-table", layout([dict(obj, x_cm=500)]), "objects[0]"),
                             ("overlap", layout([obj, dict(obj, color="blue")]), "objects"),
                             ("x-string", layout([dict(obj, x_cm="2")]), "x_cm"),
                             ("2000-objects", _many(2000, 3, False), "my_layout.json")]:
        if cmd_id == "detect-truth" and label in ("overlap", "2000-objects"):
            continue
        if cmd_id != "sort" and label == "2000-objects":
            continue
        acts = list(extra_setup) + ([] if text is None else [w("my_layout.json", text)])
        add("layout-%s-%s" % (cmd_id, label), "layout-json", argv_fn(), "error",
            token=["my_layout.json", tok] if tok != "my_layout.json" else "my_layout.json", setup=acts,
            checks=[("absent", "sortdir")] if cmd_id == "sort" else [], timeout=60)
add("layout-sort-0-objects", "layout-json", ["mearm", "sort", "--layout", "my_layout.json", "--out", "sortdir"], "error|ok",
    token="my_layout.json", setup=[w("my_layout.json", layout([]))], checks=[("absent_or_valid", "sortdir", "sort_out")])

# ======================================================================= detect
def detect_setup(*more):
    return [("copy", "{fx:frame}/frame.png", "frame.png")] + list(more)


for suffix, acts in bad_file_variants("my_image.png", ""):
    if suffix in ("truncated", "png"):
        continue
    add("detect-image-" + suffix, "image", ["mearm", "detect", "my_image.png"], "error", token="my_image.png", setup=acts)
add("detect-image-truncated", "image", ["mearm", "detect", "my_image.png"], "error", token="my_image.png",
    setup=[("copy", "{fx:frame}/frame.png", "my_image.png"), ("truncate", "my_image.png", 3000)])
add("detect-image-bitflip", "image", ["mearm", "detect", "my_image.png"], "error", token="my_image.png",
    setup=[("copy", "{fx:frame}/frame.png", "my_image.png"), ("flip", "my_image.png", 2000, 64, 0xFF)])
add("detect-image-320x240", "image", ["mearm", "detect", "my_image.png"], "error", token="my_image.png", setup=[w("my_image.png", FRAME_320)])
add("detect-image-1x1", "image", ["mearm", "detect", "my_image.png"], "error", token="my_image.png", setup=[w("my_image.png", png(1, 1))])
add("detect-image-8x8", "image", ["mearm", "detect", "my_image.png"], "error", token="my_image.png", setup=[w("my_image.png", SMALL_PNG)])
add("detect-image-16bit-ids", "image", ["mearm", "detect", "my_image.png"], "error|ok", token="my_image.png",
    setup=[("copy", "{fx:frame}/ids.png", "my_image.png")])
add("detect-image-gray-ok", "image", ["mearm", "detect", "my_image.png"], "error|ok", token="my_image.png", setup=[w("my_image.png", GRAY_640)])
add("detect-image-header-only", "image", ["mearm", "detect", "my_image.png"], "error", token="my_image.png",
    setup=[w("my_image.png", png_header_only(65535, 65535))])
add("detect-image-bomb", "image", ["mearm", "detect", "my_image.png"], "error", token="my_image.png", setup=[w("my_image.png", png_bomb)],
    timeout=60)
add("detect-image-yaml", "file-wrongkind", ["mearm", "detect", "my_image.png"], "error", token="my_image.png", setup=[w("my_image.png", CAL)])
add("detect-image-fifo", "file-special", ["mearm", "detect", "my_image.png"], "error", token="my_image.png", setup=[("fifo", "my_image.png")],
    timeout=5)
add("detect-ok", "ok", ["mearm", "detect", "frame.png", "--json"], "ok", setup=detect_setup(), checks=[("json_stdout",)])
add("detect-ok-linear-overlay", "ok", ["mearm", "detect", "frame.png", "--mapping", "linear", "--overlay", "o.png"], "ok",
    setup=detect_setup(), checks=[("valid", "o.png", "png")])
add("detect-ok-truth", "ok", ["mearm", "detect", "frame.png", "--truth", "truth.json"], "ok",
    setup=detect_setup(("copy", "{fx:frame}/truth.json", "truth.json")))
add("detect-ok-blank", "ok", ["mearm", "detect", "my_image.png"], "ok", setup=[w("my_image.png", BLANK_640)])
add("detect-mapping-bogus", "cli-string", ["mearm", "detect", "frame.png", "--mapping", "fisheye"], "error",
    token="--mapping", setup=detect_setup())
add("detect-mapping-empty", "cli-string", ["mearm", "detect", "frame.png", "--mapping", ""], "error", token="--mapping",
    setup=detect_setup())
for v, label in [("nan", "nan"), ("inf", "inf"), ("-1", "neg"), ("1e309", "1e309"), ("60", "above-camera"), ("", "empty"),
                 ("abc", "word")]:
    add("detect-height-" + label, "cli-number", ["mearm", "detect", "frame.png", "--object-height-cm", v], "error",
        token="--object-height-cm", setup=detect_setup())
add("detect-overlay-onto-dir", "out-path", ["mearm", "detect", "frame.png", "--overlay", "odir"], "error",
    any=["--overlay", "odir"], setup=detect_setup(("mkdir", "odir")))
add("detect-overlay-missing-parent", "out-path", ["mearm", "detect", "frame.png", "--overlay", "no/o.png"], "error|ok",
    any=["--overlay", "no/o.png"], setup=detect_setup(), checks=[("absent_or_valid", "no/o.png", "png")])
add("detect-overlay-bad-extension", "out-path", ["mearm", "detect", "frame.png", "--overlay", "o.xyz"], "error",
    any=["--overlay", "o.xyz"], setup=detect_setup(), checks=[("absent", "o.xyz")])
add("detect-overlay-readonly", "out-path", ["mearm", "detect", "frame.png", "--overlay", "ro/o.png"], "error",
    any=["--overlay", "ro/o.png"], setup=detect_setup(("tmpfs", "ro", {"ro": True})))
add("detect-overlay-full-disk", "disk-full", ["mearm", "detect", "frame.png", "--overlay", "full/o.png"], "error|fail",
    any=["--overlay", "full/o.png"], setup=detect_setup(("tmpfs", "full", {"fill": True})),
    checks=[("absent_or_valid", "full/o.png", "png")])
add("detect-overlay-small-disk", "disk-full", ["mearm", "detect", "frame.png", "--overlay", "full/o.png"], "error|fail",
    any=["--overlay", "full/o.png"], setup=detect_setup(("tmpfs", "full", {"size": "16k"})),
    checks=[("absent_or_valid", "full/o.png", "png")])
add("detect-overlay-preserved-on-bad-profile", "preserve", ["mearm", "detect", "frame.png", "--profile", "my_profile.yaml",
                                                             "--overlay", "o.png"], "error", token="my_profile.yaml",
    setup=detect_setup(w("o.png", SMALL_PNG), w("my_profile.yaml", mutate(PROFILE, ("median_kernel_px: 3", "median_kernel_px: 4")))),
    keep_or_whole=[("o.png", "png")])
add("detect-stdout-full", "disk-full", ["mearm", "detect", "frame.png", "--json"], "error|fail",
    any=["stdout", "standard output", "write"], setup=detect_setup(), stdout="/dev/full")
# --truth files
for suffix, acts in bad_file_variants("my_truth.json", "{}"):
    if suffix in ("truncated",):
        continue
    add("detect-truth-" + suffix, "file-" + suffix, ["mearm", "detect", "frame.png", "--truth", "my_truth.json"], "error",
        token="my_truth.json", setup=detect_setup(*acts))
for label, text, tok in [("no-objects-key", '{"things": []}', "objects"),
                         ("x-1e309", '{"objects": [{"color": "red", "x_cm": 1e309, "y_cm": 45}]}', "x_cm"),
                         ("color-missing", '{"objects": [{"x_cm": 1, "y_cm": 45}]}', "color"),
                         ("y-string", '{"objects": [{"color": "red", "x_cm": 1, "y_cm": "45"}]}', "y_cm"),
                         ("color-unknown", '{"objects": [{"color": "teal", "x_cm": 1, "y_cm": 45}]}', "teal")]:
    add("detect-truth-" + label, "truth-json", ["mearm", "detect", "frame.png", "--truth", "my_truth.json"], "error",
        token=["my_truth.json", tok], setup=detect_setup(w("my_truth.json", text)))

# ======================================================================= detection profile YAML
PROFILE_BAD = [
    ("kernel-4", [("median_kernel_px: 3", "median_kernel_px: 4")], "median_kernel_px"),
    ("kernel-negative", [("median_kernel_px: 3", "median_kernel_px: -1")], "median_kernel_px"),
    ("kernel-nan", [("median_kernel_px: 3", "median_kernel_px: .nan")], "median_kernel_px"),
    ("area-zero", [("min_area_px: 100", "min_area_px: 0")], "min_area_px"),
    ("area-negative", [("min_area_px: 100", "min_area_px: -100")], "min_area_px"),
    ("area-1e309", [("min_area_px: 100", "min_area_px: 1e309")], "min_area_px"),
    ("area-word", [("min_area_px: 100", "min_area_px: many")], "min_area_px"),
    ("roi-three", [("roi_px: [88, 0, 552, 480]", "roi_px: [88, 0, 552]")], "roi_px"),
    ("roi-negative-width", [("roi_px: [88, 0, 552, 480]", "roi_px: [88, 0, -552, 480]")], "roi_px"),
    ("roi-nan", [("roi_px: [88, 0, 552, 480]", "roi_px: [.nan, 0, 552, 480]")], "roi_px"),
    ("classes-empty", [("classes:\n", "classes: []\nold:\n")], "classes"),
    ("hue-400", [("hue_deg: [[75, 165]]", "hue_deg: [[400, 500]]")], "hue_deg"),
    ("hue-nan", [("hue_deg: [[75, 165]]", "hue_deg: [[.nan, 165]]")], "hue_deg"),
    ("hue-reversed", [("hue_deg: [[75, 165]]", "hue_deg: [[165, 75]]")], "hue_deg"),
    ("hue-flat", [("hue_deg: [[75, 165]]", "hue_deg: [75, 165]")], "hue_deg"),
    ("s-min-2", [("s_min: 0.4, v_min: 0.08}\n  - {name: blue", "s_min: 2, v_min: 0.08}\n  - {name: blue")], "s_min"),
    ("s-min-negative", [("{name: blue, hue_deg: [[190, 255]], s_min: 0.4", "{name: blue, hue_deg: [[190, 255]], s_min: -1")], "s_min"),
    ("v-min-nan", [("{name: blue, hue_deg: [[190, 255]], s_min: 0.4, v_min: 0.08}",
                    "{name: blue, hue_deg: [[190, 255]], s_min: 0.4, v_min: .nan}")], "v_min"),
    ("class-no-name", [("{name: green, hue_deg", "{hue_deg")], "name"),
    ("class-unknown-field", [("{name: green,", "{name: green, glow: 1,")], "glow"),
    ("unknown-top", [("min_area_px: 100", "min_area_px: 100\nmax_area_px: 5")], "max_area_px"),
    ("eight-classes", [("classes:\n", "classes:\n" + "".join("  - {name: c%d, hue_deg: [[0, 10]], s_min: 0.4, v_min: 0.1}\n" % i
                                                          for i in range(5)))], "classes"),
]
for label, pairs, field in PROFILE_BAD:
    add("profile-" + label, "profile-yaml", ["mearm", "detect", "frame.png", "--profile", "my_profile.yaml"], "error",
        token=["my_profile.yaml", field], setup=detect_setup(w("my_profile.yaml", mutate(PROFILE, *pairs))))
add("profile-roi-outside-frame", "profile-yaml", ["mearm", "detect", "frame.png", "--profile", "my_profile.yaml"], "error|fail",
    token=["my_profile.yaml", "roi_px"], setup=detect_setup(w("my_profile.yaml", mutate(PROFILE, ("roi_px: [88, 0, 552, 480]", "roi_px: [10000, 10000, 10, 10]")))))
for suffix, acts in bad_file_variants("my_profile.yaml", PROFILE):
    add("profile-file-" + suffix, "file-" + suffix, ["mearm", "detect", "frame.png", "--profile", "my_profile.yaml"], "error",
        token="my_profile.yaml", setup=detect_setup(*acts))
add("profile-name-unknown", "cli-string", ["mearm", "detect", "frame.png", "--profile", "sunny"], "error", token="sunny",
    setup=detect_setup())
add("profile-ok", "ok", ["mearm", "detect", "frame.png", "--profile", "my_profile.yaml"], "ok", setup=detect_setup(w("my_profile.yaml", PROFILE)))
add("profile-sort-bad", "profile-yaml", ["mearm", "sort", "--layout", "one.json", "--profile", "my_profile.yaml", "--out", "sortdir"],
    "error", token=["my_profile.yaml", "min_area_px"],
    setup=[w("one.json", ONE_JSON), w("my_profile.yaml", mutate(PROFILE, ("min_area_px: 100", "min_area_px: -100")))],
    checks=[("absent", "sortdir")])
add("profile-sort-missing", "file-missing", ["mearm", "sort", "--layout", "one.json", "--profile", "my_profile.yaml", "--out", "sortdir"],
    "error", token="my_profile.yaml", setup=[w("one.json", ONE_JSON)], checks=[("absent", "sortdir")])
add("profile-calcam-bad", "profile-yaml", ["mearm", "calibrate-camera", "--camera", "frame.png", "--profile", "my_profile.yaml",
                                            "--out", "my_cam.yaml"], "error", token=["my_profile.yaml", "hue_deg"],
    setup=detect_setup(w("my_profile.yaml", mutate(PROFILE, ("hue_deg: [[75, 165]]", "hue_deg: [[400, 500]]")))),
    checks=[("absent", "my_cam.yaml")])

# ======================================================================= camera calibration YAML
CAL_BAD = [
    ("fx-zero", [("fx_px: 831.5", "fx_px: 0")], "fx_px"),
    ("fx-negative", [("fx_px: 831.5", "fx_px: -831.5")], "fx_px"),
    ("fx-nan", [("fx_px: 831.5", "fx_px: .nan")], "fx_px"),
    ("fx-1e309", [("fx_px: 831.5", "fx_px: 1e309")], "fx_px"),
    ("fx-word", [("fx_px: 831.5", "fx_px: big")], "fx_px"),
    ("fy-inf", [("fy_px: 831.5", "fy_px: .inf")], "fy_px"),
    ("cx-nan", [("cx_px: 319.5", "cx_px: .nan")], "cx_px"),
    ("cx-far", [("cx_px: 319.5", "cx_px: 1000000")], "cx_px"),
    ("width-zero", [("width_px: 640", "width_px: 0")], "width_px"),
    ("width-negative", [("width_px: 640", "width_px: -640")], "width_px"),
    ("width-huge", [("width_px: 640", "width_px: 1000000000")], "width_px"),
    ("height-fraction", [("height_px: 480", "height_px: 2.5")], "height_px"),
    ("dist-1e308", [("distortion: [0, 0, 0, 0, 0]", "distortion: [1e308, 0, 0, 0, 0]")], "distortion"),
    ("dist-nan", [("distortion: [0, 0, 0, 0, 0]", "distortion: [.nan, 0, 0, 0, 0]")], "distortion"),
    ("dist-three", [("distortion: [0, 0, 0, 0, 0]", "distortion: [0, 0, 0]")], "distortion"),
    ("pos-nan", [("position_cm: [-0.5, 44, 52]", "position_cm: [.nan, 44, 52]")], "position_cm"),
    ("pos-two", [("position_cm: [-0.5, 44, 52]", "position_cm: [-0.5, 44]")], "position_cm"),
    ("rot-not-rotation", [("look_down: true", "rotation_B_C: [[2, 0, 0], [0, -1, 0], [0, 0, -1]]")], "rotation_B_C"),
    ("rot-nan", [("look_down: true", "rotation_B_C: [[.nan, 0, 0], [0, -1, 0], [0, 0, -1]]")], "rotation_B_C"),
    ("rot-2x3", [("look_down: true", "rotation_B_C: [[1, 0, 0], [0, -1, 0]]")], "rotation_B_C"),
    ("rot-and-look-down", [("look_down: true", "look_down: true\nrotation_B_C: [[1, 0, 0], [0, -1, 0], [0, 0, -1]]")], "rotation_B_C"),
    ("no-rotation", [("look_down: true", "")], "rotation_B_C"),
    ("look-down-word", [("look_down: true", "look_down: maybe")], "look_down"),
    ("fx-missing", [("fx_px: 831.5\n", "")], "fx_px"),
    ("unknown-field", [("cy_px: 239.5", "cy_px: 239.5\nskew_px: 0")], "skew_px"),
]
for label, pairs, field in CAL_BAD:
    add("cal-" + label, "camera-cal-yaml", ["mearm", "detect", "frame.png", "--calibration", "my_cam.yaml"], "error",
        token=["my_cam.yaml", field], setup=detect_setup(w("my_cam.yaml", mutate(CAL, *pairs))))
add("cal-under-table", "camera-cal-yaml", ["mearm", "detect", "frame.png", "--calibration", "my_cam.yaml"], "error|fail",
    token=["my_cam.yaml", "position_cm"], setup=detect_setup(w("my_cam.yaml", mutate(CAL, ("position_cm: [-0.5, 44, 52]", "position_cm: [-0.5, 44, -52]")))))
add("cal-size-mismatch", "camera-cal-yaml", ["mearm", "detect", "frame.png", "--calibration", "my_cam.yaml"], "error",
    any=["my_cam.yaml", "frame.png"], setup=detect_setup(w("my_cam.yaml", mutate(CAL, ("width_px: 640", "width_px: 320"),
                                                                       ("height_px: 480", "height_px: 240"),
                                                                       ("cx_px: 319.5", "cx_px: 159.5"),
                                                                       ("cy_px: 239.5", "cy_px: 119.5")))))
for suffix, acts in bad_file_variants("my_cam.yaml", CAL):
    add("cal-file-" + suffix, "file-" + suffix, ["mearm", "detect", "frame.png", "--calibration", "my_cam.yaml"], "error",
        token="my_cam.yaml", setup=detect_setup(*acts))
add("cal-ok", "ok", ["mearm", "detect", "frame.png", "--calibration", "my_cam.yaml"], "ok", setup=detect_setup(w("my_cam.yaml", CAL)))
for label, pairs, field in [("fx-zero", [("fx_px: 831.5", "fx_px: 0")], "fx_px"),
                            ("dist-1e308", [("distortion: [0, 0, 0, 0, 0]", "distortion: [1e308, 0, 0, 0, 0]")], "distortion"),
                            ("rot-nan", [("look_down: true", "rotation_B_C: [[.nan, 0, 0], [0, -1, 0], [0, 0, -1]]")], "rotation_B_C")]:
    add("cal-sort-" + label, "camera-cal-yaml", ["mearm", "sort", "--layout", "one.json", "--calibration", "my_cam.yaml",
                                                 "--out", "sortdir"], "error", token=["my_cam.yaml", field],
        setup=[w("one.json", ONE_JSON), w("my_cam.yaml", mutate(CAL, *pairs))], checks=[("absent", "sortdir")])
    add("cal-guess-" + label, "camera-cal-yaml", ["mearm", "calibrate-camera", "--camera", "frame.png", "--guess", "my_cam.yaml",
                                                  "--out", "my_out.yaml"], "error", token=["my_cam.yaml", field],
        setup=detect_setup(w("my_cam.yaml", mutate(CAL, *pairs))), checks=[("absent", "my_out.yaml")])
# ======================================================================= camera mount YAML (--camera-mount)
MOUNT = "position_cm: [-0.5, 44, 52]\nfovy_deg: 32.2\nyaw_deg: 0\ntilt_deg: 0\nroll_deg: 0\n"
MOUNT_BAD = [
    ("below-table", [("[-0.5, 44, 52]", "[-0.5, 44, 0]")], "position_cm"),
    ("pos-nan", [("[-0.5, 44, 52]", "[.nan, 44, 52]")], "position_cm"),
    ("pos-two", [("[-0.5, 44, 52]", "[-0.5, 44]")], "position_cm"),
    ("fovy-zero", [("fovy_deg: 32.2", "fovy_deg: 0")], "fovy_deg"),
    ("fovy-180", [("fovy_deg: 32.2", "fovy_deg: 180")], "fovy_deg"),
    ("fovy-inf", [("fovy_deg: 32.2", "fovy_deg: .inf")], "fovy_deg"),
    ("tilt-90", [("tilt_deg: 0", "tilt_deg: 90")], "tilt_deg"),
    ("roll-word", [("roll_deg: 0", "roll_deg: sideways")], "roll_deg"),
    ("yaw-1e309", [("yaw_deg: 0", "yaw_deg: 1e309")], "yaw_deg"),
    ("yaw-missing", [("yaw_deg: 0\n", "")], "yaw_deg"),
    ("unknown-field", [("roll_deg: 0", "roll_deg: 0\nheight_cm: 52")], "height_cm"),
]
for label, pairs, field in MOUNT_BAD:
    add("mount-sort-" + label, "camera-mount-yaml", ["mearm", "sort", "--layout", "one.json", "--camera-mount", "my_mount.yaml",
                                                     "--out", "sortdir"], "error", token=["my_mount.yaml", field],
        setup=[w("one.json", ONE_JSON), w("my_mount.yaml", mutate(MOUNT, *pairs))], checks=[("absent", "sortdir")])
for suffix, acts in bad_file_variants("my_mount.yaml", MOUNT):
    add("mount-file-" + suffix, "file-" + suffix, ["mearm", "sort", "--layout", "one.json", "--camera-mount", "my_mount.yaml",
                                                   "--out", "sortdir"], "error", token="my_mount.yaml",
        setup=[w("one.json", ONE_JSON)] + acts, checks=[("absent", "sortdir")])
add("mount-montecarlo-below-table", "camera-mount-yaml", ["mearm", "montecarlo", "--trials", "1", "--camera-mount", "my_mount.yaml",
                                                          "--out", "mcdir"], "error", token=["my_mount.yaml", "position_cm"],
    setup=[w("my_mount.yaml", mutate(MOUNT, ("[-0.5, 44, 52]", "[-0.5, 44, -52]")))], checks=[("absent", "mcdir")])
add("mount-sort-serial", "camera-mount-yaml", ["mearm", "sort", "--backend", "serial", "--port", "/dev/null", "--camera", "frame.png",
                                               "--camera-mount", "my_mount.yaml", "--out", "sortdir"], "error",
    token=["--camera-mount"], setup=[w("my_mount.yaml", MOUNT)], checks=[("absent", "sortdir")])
add("mount-sort-ok", "ok", ["mearm", "sort", "--layout", "one.json", "--camera-mount", "my_mount.yaml", "--out", "sortdir"], "ok",
    setup=[w("one.json", ONE_JSON), w("my_mount.yaml", MOUNT)])

add("cal-sort-missing", "file-missing", ["mearm", "sort", "--layout", "one.json", "--calibration", "my_cam.yaml", "--out", "sortdir"],
    "error", token="my_cam.yaml", setup=[w("one.json", ONE_JSON)], checks=[("absent", "sortdir")])
add("cal-guess-missing", "file-missing", ["mearm", "calibrate-camera", "--camera", "frame.png", "--guess", "my_cam.yaml",
                                          "--out", "my_out.yaml"], "error", token="my_cam.yaml", setup=detect_setup())

# ======================================================================= sort: options
SORT1 = ["mearm", "sort", "--layout", "one.json", "--out", "sortdir"]
S1 = [w("one.json", ONE_JSON)]
for v, label in [("-1", "neg"), ("abc", "word"), ("18446744073709551616", "2pow64"), ("1e30", "1e30"), ("", "empty")]:
    add("sort-seed-" + label, "seed", SORT1 + ["--seed", v], "error", token="--seed", setup=S1, checks=[("absent", "sortdir")])
add("sort-seed-max-ok", "seed", SORT1 + ["--seed", "18446744073709551615"], "ok", setup=S1,
    checks=[("valid", "sortdir", "sort_out")])
for v, label in [("bogus", "word"), ("", "empty"), ("SIM", "upper")]:
    add("sort-backend-" + label, "cli-string", SORT1 + ["--backend", v], "error", token="--backend", setup=S1,
        checks=[("absent", "sortdir")])
for v, label in [("0", "zero"), ("-1", "neg"), ("nan", "nan"), ("inf", "inf"), ("1e309", "1e309"), ("101", "above"),
                 ("", "empty")]:
    add("sort-video-fps-" + label, "cli-number", SORT1 + ["--video", "v.mp4", "--video-fps", v], "error",
        token="--video-fps", setup=S1, checks=[("absent", "sortdir"), ("absent", "v.mp4")])
add("sort-video-camera-bogus", "cli-string", SORT1 + ["--video", "v.mp4", "--video-camera", "drone"], "error",
    any=["--video-camera", "drone"], setup=S1, checks=[("absent", "sortdir")])
add("sort-errors-bogus", "cli-string", SORT1 + ["--errors", "chaos"], "error", any=["--errors", "chaos"], setup=S1,
    checks=[("absent", "sortdir")])
add("sort-servo-profile-bogus", "cli-string", SORT1 + ["--servo-profile", "turbo"], "error",
    any=["--servo-profile", "turbo"], setup=S1, checks=[("absent", "sortdir")])
add("sort-scene-missing-file", "file-missing", ["mearm", "sort", "--scene", "nothere.xml", "--out", "sortdir"], "error",
    token="nothere.xml", checks=[("absent", "sortdir")])
add("sort-scene-bogus", "cli-string", ["mearm", "sort", "--scene", "paper13", "--out", "sortdir"], "error", token="paper13",
    checks=[("absent", "sortdir")])
add("sort-scene-dir", "file-dir", ["mearm", "sort", "--scene", "sdir", "--out", "sortdir"], "error", token="sdir",
    setup=[("mkdir", "sdir")], checks=[("absent", "sortdir")])
add("sort-scene-and-layout", "cli-parse", SORT1 + ["--scene", "paper12"], "error", any=["--scene", "--layout"], setup=S1,
    checks=[("absent", "sortdir")])
add("sort-port-on-sim", "cli-parse", SORT1 + ["--port", "/dev/ttyACM0"], "error", token="--port", setup=S1)
add("sort-camera-on-sim", "cli-parse", SORT1 + ["--camera", "0"], "error", token="--camera", setup=S1)
add("sort-ok", "ok", SORT1, "ok", setup=S1, checks=[("valid", "sortdir", "sort_out")])
add("sort-ok-json", "ok", SORT1 + ["--json"], "ok", setup=S1, checks=[("json_stdout",), ("valid", "sortdir", "sort_out")])
add("sort-ok-video", "ok", SORT1 + ["--video", "v.mp4", "--video-fps", "2"], "ok", setup=S1,
    checks=[("valid", "v.mp4", "mp4"), ("valid", "sortdir", "sort_out")])
add("sort-ok-hil", "ok", SORT1 + ["--backend", "hil", "--firmware", "{fw}"], "ok", setup=S1,
    checks=[("valid", "sortdir", "sort_out")])
add("sort-ok-trial-file", "ok", ["mearm", "sort", "--trial", "my_trial.yaml", "--out", "sortdir"], "ok", setup=S1 + [w("my_trial.yaml", TRIAL)],
    checks=[("valid", "sortdir", "sort_out")])

# errors.yaml (sort --errors paper --errors-file my_errors.yaml; montecarlo --errors-file my_errors.yaml)
ERR_BAD = [
    ("offset-nan", [("joint_offset_std_deg: [0.3,", "joint_offset_std_deg: [.nan,")], "joint_offset_std_deg"),
    ("offset-three", [("joint_offset_std_deg: [0.3, 0.55, 0.55, 1.0, 1.0]", "joint_offset_std_deg: [0.3, 0.55, 0.55]")], "joint_offset_std_deg"),
    ("link-negative", [("link_length_std_cm: 0.05\n    camera: {position_std_cm: 0.25",
                        "link_length_std_cm: -0.05\n    camera: {position_std_cm: 0.25")], "link_length_std_cm"),
    ("lux-reversed", [("lux: [500, 1000]", "lux: [1000, 500]")], "lux"),
    ("lux-negative", [("lux: [500, 1000]", "lux: [-5, 1000]")], "lux"),
    ("lux-1e309", [("lux: [500, 1000]", "lux: [500, 1e309]")], "lux"),
    ("shake-inf", [("pixel_noise_std: 3\n    camera_shake_std_deg: [", "pixel_noise_std: 3\n    camera_shake_std_deg: [.inf, 0] #")], "camera_shake_std_deg"),
    ("shake-huge", [("pixel_noise_std: 3\n    camera_shake_std_deg: [", "pixel_noise_std: 3\n    camera_shake_std_deg: [0, 45] #")], "camera_shake_std_deg"),
    ("pixel-missing", [("    pixel_noise_std: 3\n    camera_shake_std_deg: ", "    camera_shake_std_deg: ")], "pixel_noise_std"),
    ("pixel-word", [("pixel_noise_std: 3\n    camera_shake", "pixel_noise_std: high\n    camera_shake")], "pixel_noise_std"),
    ("unknown-field", [("    link_length_std_cm: 0.05\n    camera: {position_std_cm: 0.25",
                        "    magic_std: 1\n    link_length_std_cm: 0.05\n    camera: {position_std_cm: 0.25")], "magic_std"),
    ("position-inf", [("position_std_cm: 0.25", "position_std_cm: .inf")], "position_std_cm"),
    ("focal-huge", [("focal_std_pct: 0.3, principal_point_std_px: 1}\n    pixel_noise_std: 3\n",
                     "focal_std_pct: 1e308, principal_point_std_px: 1}\n    pixel_noise_std: 3\n")], "focal_std_pct"),
    ("hue-negative", [("hue_std_deg: 4,", "hue_std_deg: -4,")], "hue_std_deg"),
    ("saturation-nan", [("saturation_std: 0.05,", "saturation_std: .nan,")], "saturation_std"),
    ("servo-profile-unknown", [("servo_profile: paper\n    joint_offset_std_deg: [0.3", "servo_profile: turbo\n    joint_offset_std_deg: [0.3")], "turbo"),
    ("principal-negative", [("principal_point_std_px: 1}\n    pixel_noise_std: 3\n    camera_shake",
                             "principal_point_std_px: -1}\n    pixel_noise_std: 3\n    camera_shake")], "principal_point_std_px"),
    ("rotation-1e309", [("rotation_std_deg: 0.25", "rotation_std_deg: 1e309")], "rotation_std_deg"),
    ("arm-focal-nan", [("camera_focal_pct: 0, camera_principal_offset_px: [0, 0]}\n    servo_profile: paper",
                        "camera_focal_pct: .nan, camera_principal_offset_px: [0, 0]}\n    servo_profile: paper")], "arm.camera_focal_pct"),
    ("arm-principal-1e309", [("camera_principal_offset_px: [0, 0]}\n    servo_profile: paper",
                              "camera_principal_offset_px: [0, 1e309]}\n    servo_profile: paper")], "camera_principal_offset_px"),
]
for label, pairs, field in ERR_BAD:
    add("errors-" + label, "errors-yaml", SORT1 + ["--errors", "paper", "--errors-file", "my_errors.yaml"], "error",
        token=["my_errors.yaml", field], setup=S1 + [w("my_errors.yaml", mutate(ERRORS, *pairs))], checks=[("absent", "sortdir")])
add("errors-no-paper-profile", "errors-yaml", SORT1 + ["--errors", "paper", "--errors-file", "my_errors.yaml"], "error",
    token=["my_errors.yaml", "paper"], setup=S1 + [w("my_errors.yaml", "profiles:\n  nominal:\n" + ERRORS.split("  nominal:\n")[1].split("  # The paper")[0])])
for suffix, acts in bad_file_variants("my_errors.yaml", ERRORS):
    add("errors-file-" + suffix, "file-" + suffix, SORT1 + ["--errors", "paper", "--errors-file", "my_errors.yaml"], "error",
        token="my_errors.yaml", setup=S1 + acts, checks=[("absent", "sortdir")])
for label in ["offset-nan", "lux-reversed", "pixel-missing", "unknown-field", "servo-profile-unknown"]:
    pairs, field = [(p, f) for (l, p, f) in ERR_BAD if l == label][0]
    add("errors-mc-" + label, "errors-yaml", ["mearm", "montecarlo", "--trials", "1", "--errors-file", "my_errors.yaml", "--out", "mcdir"],
        "error", token=["my_errors.yaml", field], setup=[w("my_errors.yaml", mutate(ERRORS, *pairs))], checks=[("absent", "mcdir")])
for suffix in ["missing", "dir", "binary"]:
    acts = dict(bad_file_variants("my_errors.yaml", ERRORS))[suffix]
    add("errors-mc-file-" + suffix, "file-" + suffix, ["mearm", "montecarlo", "--trials", "1", "--errors-file", "my_errors.yaml",
                                                       "--out", "mcdir"], "error", token="my_errors.yaml", setup=acts,
        checks=[("absent", "mcdir")])

# servos.yaml (sort --servos my_servos.yaml --servo-profile nominal)
SERVO_BAD = [
    ("min-above-max", [("base:          {min_deg: 20,  max_deg: 160, max_speed_deg_s: 400, resolution_deg: 0,",
                        "base:          {min_deg: 170,  max_deg: 160, max_speed_deg_s: 400, resolution_deg: 0,")], "min_deg"),
    ("speed-zero", [("max_speed_deg_s: 400, resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}\n    shoulder",
                     "max_speed_deg_s: 0, resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}\n    shoulder")], "max_speed_deg_s"),
    ("speed-negative", [("max_speed_deg_s: 400, resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}\n    shoulder",
                         "max_speed_deg_s: -400, resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}\n    shoulder")], "max_speed_deg_s"),
    ("speed-nan", [("max_speed_deg_s: 400, resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}\n    shoulder",
                    "max_speed_deg_s: .nan, resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}\n    shoulder")], "max_speed_deg_s"),
    ("resolution-negative", [("resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}\n    elbow",
                              "resolution_deg: -1, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}\n    elbow")], "resolution_deg"),
    ("deadband-nan", [("deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}\n    gripper_pitch", "deadband_deg: .nan, backlash_deg: 0, stop_std_deg: 0}\n    gripper_pitch")], "deadband_deg"),
    ("backlash-1e309", [("backlash_deg: 0, stop_std_deg: 0}\n    gripper:", "backlash_deg: 1e309, stop_std_deg: 0}\n    gripper:")], "backlash_deg"),
    ("deadband-1e300", [("deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}\n    gripper_pitch", "deadband_deg: 1e300, backlash_deg: 0, stop_std_deg: 0}\n    gripper_pitch")], "deadband_deg"),
    ("stop-std-negative", [("backlash_deg: 0, stop_std_deg: 0}\n    elbow", "backlash_deg: 0, stop_std_deg: -1}\n    elbow")], "stop_std_deg"),
    ("missing-joint", [("    gripper:       {min_deg: 0,   max_deg: 90,  max_speed_deg_s: 353, resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}\n", "")], "gripper"),
    ("unknown-field", [("backlash_deg: 0, stop_std_deg: 0}\n    shoulder", "backlash_deg: 0, stop_std_deg: 0, torque_nm: 3}\n    shoulder")], "torque_nm"),
    ("unknown-joint", [("  nominal:\n", "  nominal:\n    wrist:         {min_deg: 0, max_deg: 10, max_speed_deg_s: 100, resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}\n")], "wrist"),
    ("speed-word", [("max_speed_deg_s: 400, resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}\n    shoulder",
                     "max_speed_deg_s: fast, resolution_deg: 0, deadband_deg: 0, backlash_deg: 0, stop_std_deg: 0}\n    shoulder")], "max_speed_deg_s"),
]
for label, pairs, field in SERVO_BAD:
    add("servos-" + label, "servos-yaml", SORT1 + ["--servos", "my_servos.yaml", "--servo-profile", "nominal"], "error",
        token=["my_servos.yaml", field], setup=S1 + [w("my_servos.yaml", mutate(SERVOS, *pairs))], checks=[("absent", "sortdir")])
for suffix, acts in bad_file_variants("my_servos.yaml", SERVOS):
    add("servos-file-" + suffix, "file-" + suffix, SORT1 + ["--servos", "my_servos.yaml", "--servo-profile", "nominal"], "error",
        token="my_servos.yaml", setup=S1 + acts, checks=[("absent", "sortdir")])
add("servos-profile-not-in-file", "servos-yaml", SORT1 + ["--servos", "my_servos.yaml", "--servo-profile", "arduino"], "error",
    any=["arduino"], setup=S1 + [w("my_servos.yaml", "profiles:\n  nominal:\n" + SERVOS.split("  nominal:\n")[1].split("  # An Uno")[0])])

# servo_calibration.yaml (sort --backend hil; calibrate)
SC_BAD = [
    ("us-per-deg-zero", [("base:          {center_deg: 90,  center_us: 1500, us_per_deg: 10,", "base:          {center_deg: 90,  center_us: 1500, us_per_deg: 0,")], "us_per_deg"),
    ("us-per-deg-nan", [("base:          {center_deg: 90,  center_us: 1500, us_per_deg: 10,", "base:          {center_deg: 90,  center_us: 1500, us_per_deg: .nan,")], "us_per_deg"),
    ("us-per-deg-1e309", [("base:          {center_deg: 90,  center_us: 1500, us_per_deg: 10,", "base:          {center_deg: 90,  center_us: 1500, us_per_deg: 1e309,")], "us_per_deg"),
    ("direction-2", [("us_per_deg: 10, direction: 1}\n  shoulder", "us_per_deg: 10, direction: 2}\n  shoulder")], "direction"),
    ("direction-0", [("us_per_deg: 10, direction: 1}\n  elbow", "us_per_deg: 10, direction: 0}\n  elbow")], "direction"),
    ("center-us-huge", [("shoulder:      {center_deg: 90,  center_us: 1500", "shoulder:      {center_deg: 90,  center_us: 100000")], "center_us"),
    ("center-us-negative", [("elbow:         {center_deg: -90, center_us: 1500", "elbow:         {center_deg: -90, center_us: -1500")], "center_us"),
    ("center-deg-nan", [("gripper_pitch: {center_deg: 0,", "gripper_pitch: {center_deg: .nan,")], "center_deg"),
    ("missing-joint", [("  gripper:       {center_deg: 30,  center_us: 1500, us_per_deg: 10, direction: 1}\n", "")], "gripper"),
    ("unknown-field", [("us_per_deg: 10, direction: 1}\n  shoulder", "us_per_deg: 10, direction: 1, trim: 3}\n  shoulder")], "trim"),
    ("word", [("base:          {center_deg: 90,", "base:          {center_deg: ninety,")], "center_deg"),
]
HIL1 = SORT1 + ["--backend", "hil", "--firmware", "{fw}"]
CALIB = ["mearm", "calibrate", "--joint", "base", "--from", "80", "--to", "100", "--step", "10", "--dwell", "0.1"]
for i, (label, pairs, field) in enumerate(SC_BAD):
    add("servocal-hil-" + label, "servo-cal-yaml", HIL1 + ["--servo-calibration", "my_servocal.yaml"], "error",
        token=["my_servocal.yaml", field], setup=S1 + [w("my_servocal.yaml", mutate(SERVO_CAL, *pairs))], checks=[("absent", "sortdir")])
    if i % 2 == 0:
        add("servocal-calibrate-" + label, "servo-cal-yaml", CALIB + ["--servo-calibration", "my_servocal.yaml"], "error",
            token=["my_servocal.yaml", field], setup=[w("my_servocal.yaml", mutate(SERVO_CAL, *pairs))])
for suffix, acts in bad_file_variants("my_servocal.yaml", SERVO_CAL):
    add("servocal-file-" + suffix, "file-" + suffix, HIL1 + ["--servo-calibration", "my_servocal.yaml"], "error", token="my_servocal.yaml",
        setup=S1 + acts, checks=[("absent", "sortdir")])
add("servocal-on-sim", "cli-parse", SORT1 + ["--servo-calibration", "my_servocal.yaml"], "error", token="--servo-calibration",
    setup=S1 + [w("my_servocal.yaml", SERVO_CAL)])

# trial YAML (sort --trial my_trial.yaml)
TRIAL_FIELD_ERRORS = {"unknown-key", "backend-bogus", "seed-negative", "seed-word", "seed-1e30", "trial-negative",
                      "sleep-word"}  # a bad value in the file: file:line: field; the others name the value or option
TRIAL_BAD = [
    ("unknown-key", [("sleep: true", "sleep: true\nturbo: true")], "turbo"),
    ("backend-bogus", [("backend: sim", "backend: quantum")], "backend"),
    ("seed-negative", [("seed: 1", "seed: -1")], "seed"),
    ("seed-word", [("seed: 1", "seed: abc")], "seed"),
    ("seed-1e30", [("seed: 1", "seed: 1e30")], "seed"),
    ("trial-negative", [("trial: 0", "trial: -5")], "trial"),
    ("sleep-word", [("sleep: true", "sleep: maybe")], "sleep"),
    ("scene-and-layout", [('scene: ""', "scene: paper12")], "layout"),
    ("layout-missing", [("layout: one.json", "layout: nothere.json")], "nothere.json"),
    ("errors-bogus", [("errors: nominal", "errors: chaos")], "chaos"),
    ("detection-missing-file", [("detection: default", "detection: nothere.yaml")], "nothere.yaml"),
    ("serial-no-port", [("backend: sim", "backend: serial")], "port"),
    ("port-on-sim", [('port: ""', "port: /dev/ttyACM0")], "port"),
    ("record-onto-file", [('record_frames: ""', "record_frames: one.json")], "record_frames"),
]
for label, pairs, field in TRIAL_BAD:
    add("trial-" + label, "trial-yaml", ["mearm", "sort", "--trial", "my_trial.yaml", "--out", "sortdir"], "error",
        token=["my_trial.yaml", field] if label in TRIAL_FIELD_ERRORS else field,
        setup=S1 + [w("my_trial.yaml", mutate(TRIAL, *pairs))],
        preserve=["one.json"], checks=[("absent", "sortdir")])
for suffix, acts in bad_file_variants("my_trial.yaml", TRIAL):
    add("trial-file-" + suffix, "file-" + suffix, ["mearm", "sort", "--trial", "my_trial.yaml", "--out", "sortdir"], "error",
        token="my_trial.yaml", setup=S1 + acts, checks=[("absent", "sortdir")])
add("trial-top-list", "trial-yaml", ["mearm", "sort", "--trial", "my_trial.yaml", "--out", "sortdir"], "error", token="my_trial.yaml",
    setup=S1 + [w("my_trial.yaml", "- scene: paper12\n")])

# firmware ELFs (sort --backend hil --firmware; board --firmware)
FW_BAD = [
    ("missing", []),
    ("dir", [("mkdir", "my_fw.elf")]),
    ("empty", [w("my_fw.elf", "")]),
    ("text", [w("my_fw.elf", "this is not an ELF\n" * 20)]),
    ("x86-elf", [("copy", "/bin/true", "my_fw.elf")]),
    ("png", [w("my_fw.elf", SMALL_PNG)]),
    ("truncated-64", [("copy", "{fw}", "my_fw.elf"), ("truncate", "my_fw.elf", 64)]),
    ("truncated-half", [("copy", "{fw}", "my_fw.elf"), ("truncate", "my_fw.elf", 0.5)]),
    ("bitflip-class", [("copy", "{fw}", "my_fw.elf"), ("flip", "my_fw.elf", 4, 1, 0x07)]),
    ("bitflip-machine", [("copy", "{fw}", "my_fw.elf"), ("flip", "my_fw.elf", 18, 1, 0x6D)]),
]
for label, acts in FW_BAD:
    add("fw-hil-" + label, "firmware-elf", HIL1[:-1] + ["my_fw.elf"], "error", token="my_fw.elf", setup=S1 + acts,
        checks=[("absent", "sortdir")], timeout=15)
    add("fw-board-" + label, "firmware-elf", ["mearm", "board", "--firmware", "my_fw.elf", "--seconds", "0.5"], "error",
        token="my_fw.elf", setup=acts, timeout=15)
add("fw-hil-bitflip-text", "firmware-elf", HIL1[:-1] + ["my_fw.elf"], "error|fail", token="my_fw.elf",
    setup=S1 + [("copy", "{fw}", "my_fw.elf"), ("flip", "my_fw.elf", 0.3, 256, 0xFF)], timeout=25)
add("fw-hil-garbage-text", "firmware-elf", HIL1[:-1] + ["my_fw.elf"], "error|fail", token="my_fw.elf",
    setup=S1 + [("copy", "{fw}", "my_fw.elf"), ("scramble_text", "my_fw.elf")], timeout=25)
add("fw-hil-on-serial", "cli-parse", ["mearm", "sort", "--backend", "serial", "--port", "ttyfake", "--camera", "rec",
                                       "--calibration", "rec/calibration.yaml", "--firmware", "{fw}", "--out", "sortdir"],
    "error", token="--firmware", setup=[("copy", "{fx:rec}/rec", "rec"), ("pty", "ttyfake")])

# serial backend: ports and cameras
SERIAL = ["mearm", "sort", "--backend", "serial", "--calibration", "rec/calibration.yaml", "--out", "sortdir"]
REC = [("copy", "{fx:rec}/rec", "rec")]
add("port-missing", "port", SERIAL + ["--port", "nothere", "--camera", "rec"], "error|fail", token="nothere", setup=REC)
add("port-regular-file", "port", SERIAL + ["--port", "pfile", "--camera", "rec"], "error", token="pfile",
    setup=REC + [w("pfile", "not a tty\n")], preserve=["pfile"])
add("port-directory", "port", SERIAL + ["--port", "pdir", "--camera", "rec"], "error", token="pdir", setup=REC + [("mkdir", "pdir")])
add("port-dev-null", "port", SERIAL + ["--port", "/dev/null", "--camera", "rec"], "error", token="/dev/null", setup=REC)
add("port-empty", "port", SERIAL + ["--port", "", "--camera", "rec"], "error", token="--port", setup=REC)
add("port-none", "port", SERIAL + ["--camera", "rec"], "error", token="--port", setup=REC)
add("serial-no-camera", "port", SERIAL + ["--port", "ttyfake"], "error", token="--camera", setup=REC + [("pty", "ttyfake")])
add("serial-errors-paper", "cli-parse", SERIAL + ["--port", "ttyfake", "--camera", "rec", "--errors", "paper"], "error",
    token="--errors", setup=REC + [("pty", "ttyfake")])
add("serial-no-calibration", "cli-parse", ["mearm", "sort", "--backend", "serial", "--port", "ttyfake", "--camera", "rec",
                                           "--out", "sortdir"], "error|fail", any=["--calibration", "ttyfake"],
    setup=REC + [("pty", "ttyfake")], timeout=20,
    note="a recording carries its calibration.yaml: refusing, or using it and then failing on the silent pty, are both fine")
for label, cam, acts in [
        ("missing", "nothere", []),
        ("empty-dir", "cdir", [("mkdir", "cdir")]),
        ("dir-of-text", "cdir", [("mkdir", "cdir"), w("cdir/a.txt", "hello\n"), w("cdir/b.txt", "world\n")]),
        ("yaml-file", "my_cam.yaml", [w("my_cam.yaml", CAL)]),
        ("wrong-size-image", "small.png", [w("small.png", FRAME_320)]),
        ("dir-wrong-size", "cdir", [("mkdir", "cdir"), w("cdir/frame_0000.png", FRAME_320)]),
        ("garbage-video", "v.mp4", [w("v.mp4", GARBAGE)]),
        ("v4l2-absent", "/dev/video99", []),
]:
    add("camera-" + label, "image", SERIAL + ["--port", "ttyfake", "--camera", cam], "error" if label != "v4l2-absent" else "error|fail",
        token=cam, setup=REC + [("pty", "ttyfake")] + acts, timeout=30)
add("calcam-camera-v4l2-absent", "image", ["mearm", "calibrate-camera", "--camera", "/dev/video99", "--out", "my_cam.yaml"],
    "error|fail", token="/dev/video99", checks=[("absent", "my_cam.yaml")])

# --out policy, early writes and preservation (sort)
EARLIER = [("copy", "{fx:sort1}/out", "sortdir")]
add("sort-out-onto-file", "out-policy", SORT1, "error", any=["--out", "sortdir"], setup=S1 + [w("sortdir", "a user's file\n")],
    preserve=["sortdir"])
add("sort-out-user-files", "out-policy", SORT1, "error", any=["--out", "sortdir"], setup=S1 + user_files("sortdir"), preserve=["sortdir"])
add("sort-out-user-files-force", "out-policy", SORT1 + ["--force"], "ok", setup=S1 + user_files("sortdir"),
    checks=[("valid", "sortdir", "sort_out")])
add("sort-out-campaign", "out-policy", ["mearm", "sort", "--layout", "one.json", "--out", "mcdir"], "error", any=["--out", "mcdir"],
    setup=S1 + [("copy", "{fx:mc3}/mc", "mcdir")], preserve=["mcdir"])
add("sort-out-earlier-sort-ok", "out-policy", SORT1, "ok", setup=S1 + EARLIER, checks=[("valid", "sortdir", "sort_out")])
add("sort-out-empty-string", "out-path", ["mearm", "sort", "--layout", "one.json", "--out", ""], "error", token="--out", setup=S1)
add("sort-out-missing-parent", "out-path", ["mearm", "sort", "--layout", "one.json", "--out", "a/b/out"], "error|ok",
    any=["--out", "a/b/out"], setup=S1, checks=[("absent_or_valid", "a/b/out", "sort_out")])
add("sort-out-readonly", "out-path", ["mearm", "sort", "--layout", "one.json", "--out", "ro/out"], "error",
    any=["--out", "ro/out"], setup=S1 + [("tmpfs", "ro", {"ro": True})])
add("sort-out-full-disk", "disk-full", ["mearm", "sort", "--layout", "one.json", "--out", "full/out"], "error|fail",
    any=["--out", "full/out", "routes.csv", "trial.json", "trial.yaml"], setup=S1 + [("tmpfs", "full", {"fill": True})],
    checks=[("no_torn", "full")])
add("sort-out-full-after-earlier", "disk-full", ["mearm", "sort", "--scene", "paper12", "--out", "full/out"], "error|fail|ok",
    any=["--out", "full/out", "routes.csv", "trial.json", "trial.yaml"],
    setup=[("tmpfs", "full", {"size": "64k"}), ("copy", "{fx:sort1}/out", "full/out"), ("fill", "full")],
    keep_or_whole=[("full/out", "sort_out")], checks=[("no_torn", "full")])
add("sort-preserve-bad-errors-file", "preserve", SORT1 + ["--errors", "paper", "--errors-file", "my_errors.yaml"], "error",
    token="my_errors.yaml", setup=S1 + EARLIER + [w("my_errors.yaml", mutate(ERRORS, ("lux: [500, 1000]", "lux: [1000, 500]")))],
    keep_or_whole=[("sortdir", "sort_out")])
add("sort-preserve-bad-fps", "preserve", SORT1 + ["--video", "v.mp4", "--video-fps", "0"], "error", token="--video-fps",
    setup=S1 + EARLIER, keep_or_whole=[("sortdir", "sort_out")])
add("sort-preserve-video-missing-dir", "preserve", SORT1 + ["--video", "nodir/v.mp4"], "error|ok",
    any=["--video", "nodir/v.mp4"], setup=S1 + EARLIER, keep_or_whole=[("sortdir", "sort_out")],
    checks=[("absent_or_valid", "nodir/v.mp4", "mp4")],
    note="the video's folder is made, as --out's and --record-frames' are: a whole video there is a success")
add("sort-preserve-video-onto-dir", "preserve", SORT1 + ["--video", "vdir"], "error", any=["--video", "vdir"],
    setup=S1 + EARLIER + [("mkdir", "vdir")], preserve=["vdir"], keep_or_whole=[("sortdir", "sort_out")])
add("sort-preserve-video-readonly", "preserve", SORT1 + ["--video", "ro/v.mp4"], "error|fail", any=["--video", "ro/v.mp4"],
    setup=S1 + EARLIER + [("tmpfs", "ro", {"ro": True})], keep_or_whole=[("sortdir", "sort_out")])
add("sort-preserve-video-full", "preserve", SORT1 + ["--video", "full/v.mp4"], "error|fail", any=["--video", "full/v.mp4"],
    setup=S1 + EARLIER + [("tmpfs", "full", {"size": "16k"})], keep_or_whole=[("sortdir", "sort_out")],
    checks=[("absent_or_valid", "full/v.mp4", "mp4")])
add("sort-preserve-record-onto-file", "preserve", SORT1 + ["--record-frames", "rfile"], "error",
    any=["--record-frames", "rfile"], setup=S1 + EARLIER + [w("rfile", "mine\n")], preserve=["rfile"], keep_or_whole=[("sortdir", "sort_out")])
add("sort-preserve-record-readonly", "preserve", SORT1 + ["--record-frames", "ro/rec"], "error|fail",
    any=["--record-frames", "ro/rec"], setup=S1 + EARLIER + [("tmpfs", "ro", {"ro": True})], keep_or_whole=[("sortdir", "sort_out")])
add("sort-preserve-record-full", "preserve", SORT1 + ["--record-frames", "full/rec"], "error|fail",
    any=["--record-frames", "full/rec", "frame_"], setup=S1 + EARLIER + [("tmpfs", "full", {"size": "16k"})],
    keep_or_whole=[("sortdir", "sort_out")], checks=[("no_torn", "full")])
add("sort-preserve-bad-port", "preserve", SERIAL + ["--port", "pfile", "--camera", "rec"], "error", token="pfile",
    setup=REC + EARLIER + [w("pfile", "x\n")], keep_or_whole=[("sortdir", "sort_out")])
add("sort-record-user-files", "out-policy", SORT1 + ["--record-frames", "rec"], "error", any=["--record-frames", "rec"],
    setup=S1 + [("mkdir", "rec"), w("rec/holiday.png", SMALL_PNG), w("rec/list.txt", "mine\n")], preserve=["rec"])
add("sort-record-earlier-ok", "out-policy", SORT1 + ["--record-frames", "rec"], "ok",
    setup=S1 + [("copy", "{fx:rec}/rec", "rec")], checks=[("no_torn", "rec")])
add("sort-video-replace-ok", "out-policy", SORT1 + ["--video", "v.mp4", "--video-fps", "2"], "ok",
    setup=S1 + [w("v.mp4", GARBAGE[:100])], checks=[("valid", "v.mp4", "mp4")])

# kill faults (sort)
ROUTE_RE = r"^\s*object\s+\d+"
add("kill-sort-sigkill", "kill", slow=True, setup=EARLIER, steps=[
    step(["mearm", "sort", "--scene", "paper12", "--out", "sortdir"], "killed",
         kill={"when": {"stdout_re": ROUTE_RE, "count": 4, "or_after": 1.5}, "sig": "KILL", "target": "group"},
         keep_or_whole=[("sortdir", "sort_out")], checks=[("journal", "sortdir")])])
add("kill-sort-sigint", "kill", slow=True, setup=EARLIER, steps=[
    step(["mearm", "sort", "--scene", "paper12", "--out", "sortdir"], "killed",
         kill={"when": {"stdout_re": ROUTE_RE, "count": 4, "or_after": 1.5}, "sig": "INT", "target": "group", "grace": 10},
         keep_or_whole=[("sortdir", "sort_out")], checks=[("journal", "sortdir")])])
add("kill-sort-sigterm-fresh", "kill", slow=True, steps=[
    step(["mearm", "sort", "--scene", "paper12", "--out", "sortdir"], "killed",
         kill={"when": {"stdout_re": ROUTE_RE, "count": 6, "or_after": 1.5}, "sig": "TERM", "target": "parent", "grace": 10},
         checks=[("absent_or_valid", "sortdir", "sort_out"), ("journal", "sortdir")])])
add("kill-sort-hil-sigint", "kill", slow=True, steps=[
    step(["mearm", "sort", "--scene", "paper12", "--backend", "hil", "--firmware", "{fw}", "--out", "sortdir"], "killed",
         kill={"when": {"stdout_re": ROUTE_RE, "count": 3, "or_after": 1.5}, "sig": "INT",
                               "target": "group", "grace": 10},
         checks=[("absent_or_valid", "sortdir", "sort_out")])])

# ======================================================================= montecarlo
MC = ["mearm", "montecarlo", "--seed", "1", "--profile", "nominal"]
for v, label in [("0", "zero"), ("-1", "neg"), ("nan", "nan"), ("1e309", "1e309"), ("abc", "word"), ("", "empty"),
                 ("2147483648", "int-overflow"), ("2.5", "fraction")]:
    add("mc-trials-" + label, "cli-number", MC + ["--trials", v, "--out", "mcdir"], "error", token="--trials",
        checks=[("absent", "mcdir")])
for v, label in [("0", "zero"), ("-1", "neg"), ("65", "above"), ("100000", "huge"), ("nan", "nan"), ("abc", "word"),
                 ("1e309", "1e309")]:
    add("mc-jobs-" + label, "cli-number", MC + ["--trials", "1", "--jobs", v, "--out", "mcdir"], "error", token="--jobs",
        checks=[("absent", "mcdir")])
for v, label in [("-1", "neg"), ("abc", "word"), ("18446744073709551616", "2pow64"), ("", "empty")]:
    add("mc-seed-" + label, "seed", ["mearm", "montecarlo", "--trials", "1", "--seed", v, "--out", "mcdir"], "error",
        token="--seed", checks=[("absent", "mcdir")])
for v, label in [("chaos", "word"), ("", "empty")]:
    add("mc-profile-" + label, "cli-string", ["mearm", "montecarlo", "--trials", "1", "--profile", v, "--out", "mcdir"], "error",
        any=["--profile"] + ([v] if v else []), checks=[("absent", "mcdir")])
MC1 = MC + ["--trials", "1", "--jobs", "1"]
add("mc-out-onto-file", "out-policy", MC1 + ["--out", "mcdir"], "error", any=["--out", "mcdir"], setup=[w("mcdir", "mine\n")],
    preserve=["mcdir"])
add("mc-out-user-files", "out-policy", MC1 + ["--out", "userdir"], "error", any=["--out", "userdir"], setup=user_files("userdir"),
    preserve=["userdir"])
add("mc-out-user-files-force", "out-policy", MC1 + ["--out", "userdir", "--force"], "ok", setup=user_files("userdir"),
    checks=[("valid", "userdir", "campaign")], slow=True)
add("mc-out-sort-result", "out-policy", MC1 + ["--out", "sortdir"], "error", any=["--out", "sortdir"], setup=EARLIER,
    preserve=["sortdir"])
add("mc-out-earlier-campaign", "out-policy", MC1 + ["--out", "mcdir"], "error|ok", any=["--out", "mcdir", "--resume"],
    setup=[("copy", "{fx:mc3}/mc", "mcdir")], keep_or_whole=[("mcdir", "campaign")])
add("mc-out-empty-string", "out-path", MC1 + ["--out", ""], "error", token="--out")
add("mc-out-readonly", "out-path", MC1 + ["--out", "ro/mcdir"], "error", any=["--out", "ro/mcdir"], setup=[("tmpfs", "ro", {"ro": True})])
add("mc-out-full-disk", "disk-full", MC1 + ["--out", "full/mcdir"], "error|fail",
    any=["--out", "full/mcdir", "trials.csv", "routes.csv", "campaign.json"], setup=[("tmpfs", "full", {"fill": True})],
    checks=[("no_torn", "full")])
add("mc-out-small-disk", "disk-full", MC1 + ["--out", "full/mcdir"], "error|fail",
    any=["full/mcdir", ".csv", ".json", ".png", ".html", "plots"], setup=[("tmpfs", "full", {"size": "64k"})],
    checks=[("no_torn", "full")], slow=True)
add("mc-preserve-bad-trials", "preserve", MC + ["--trials", "0", "--out", "mcdir", "--resume"], "error", token="--trials",
    setup=[("copy", "{fx:mc3}/mc", "mcdir")], keep_or_whole=[("mcdir", "campaign")])
add("mc-preserve-bad-errors-file", "preserve", MC + ["--trials", "3", "--out", "mcdir", "--errors-file", "my_errors.yaml"], "error",
    token="my_errors.yaml", setup=[("copy", "{fx:mc3}/mc", "mcdir"), w("my_errors.yaml", mutate(ERRORS, ("lux: [750, 750]", "lux: [750, .nan]")))],
    keep_or_whole=[("mcdir", "campaign")])
add("mc-ok-json", "ok", MC1 + ["--out", "mcdir", "--json"], "ok", checks=[("json_stdout",), ("valid", "mcdir", "campaign")], slow=True)
# resume
add("mc-resume-nothing", "resume", MC + ["--trials", "1", "--out", "mcdir", "--resume"], "error|ok", any=["--resume", "mcdir"],
    setup=[("mkdir", "mcdir")], checks=[("absent_or_valid", "mcdir", "campaign")], note="nothing to resume: refuse, or start")
add("mc-resume-no-dir", "resume", MC + ["--trials", "1", "--out", "nothere", "--resume"], "error|ok", any=["--resume", "nothere"],
    checks=[("absent_or_valid", "nothere", "campaign")], note="nothing to resume: refuse, or start")
add("mc-resume-user-files", "resume", MC + ["--trials", "1", "--out", "userdir", "--resume"], "error",
    any=["--resume", "userdir"], setup=user_files("userdir"), preserve=["userdir"])
add("mc-resume-other-seed", "resume", ["mearm", "montecarlo", "--seed", "2", "--profile", "nominal", "--trials", "3",
                                       "--out", "mcdir", "--resume"], "error", token="--seed",
    setup=[("copy", "{fx:mc3}/mc", "mcdir"), ("mc_cut", "mcdir", 1, None)], preserve=["mcdir"])
add("mc-resume-other-profile", "resume", ["mearm", "montecarlo", "--seed", "1", "--profile", "paper", "--trials", "3",
                                          "--out", "mcdir", "--resume"], "error", token="--profile",
    setup=[("copy", "{fx:mc3}/mc", "mcdir"), ("mc_cut", "mcdir", 1, None)], preserve=["mcdir"])
add("mc-resume-campaign-json-garbage", "resume", MC + ["--trials", "3", "--out", "mcdir", "--resume"], "error",
    token="campaign.json", setup=[("copy", "{fx:mc3}/mc", "mcdir"), ("mc_cut", "mcdir", 1, None), w("mcdir/campaign.json", GARBAGE[:300])],
    preserve=["mcdir"])
add("mc-resume-campaign-json-missing", "resume", MC + ["--trials", "3", "--out", "mcdir", "--resume"], "error",
    token="campaign.json", setup=[("copy", "{fx:mc3}/mc", "mcdir"), ("mc_cut", "mcdir", 1, None), ("rm", "mcdir/campaign.json")],
    preserve=["mcdir"])
add("mc-resume-disagree", "resume", MC + ["--trials", "3", "--out", "mcdir", "--resume"], "error",
    any=["routes.csv", "trials.csv"], setup=[("copy", "{fx:mc3}/mc", "mcdir"), ("mc_cut", "mcdir", 1, None),
                                            ("copy", "{fx:mc3}/mc/trials.csv", "mcdir/trials.csv")],
    note="trials.csv lists 3 trials, routes.csv holds only trial 0's routes", preserve=["mcdir"])
add("mc-resume-trials-garbage-row", "resume", MC + ["--trials", "3", "--out", "mcdir", "--resume"], "error",
    token="trials.csv", setup=[("copy", "{fx:mc3}/mc", "mcdir"), ("mc_cut", "mcdir", 1, None),
                               ("append", "mcdir/trials.csv", "x,y,z\n")], preserve=["mcdir"])
add("mc-resume-routes-torn", "resume", slow=True, setup=[("copy", "{fx:mc3}/mc", "mcdir"), ("mc_cut", "mcdir", 1, "routes")], steps=[
    step(MC + ["--trials", "3", "--jobs", "2", "--out", "mcdir", "--resume"], "ok",
         checks=[("same", "mcdir/routes.csv", "{fx:mc3}/mc/routes.csv"), ("valid", "mcdir", "campaign")]),
    step(["mearm", "report", "mcdir"], "ok", checks=[("valid", "mcdir", "campaign")])])
add("mc-resume-trials-torn", "resume", slow=True, setup=[("copy", "{fx:mc3}/mc", "mcdir"), ("mc_cut", "mcdir", 2, "trials")], steps=[
    step(MC + ["--trials", "3", "--jobs", "2", "--out", "mcdir", "--resume"], "ok",
         checks=[("same", "mcdir/routes.csv", "{fx:mc3}/mc/routes.csv"), ("valid", "mcdir", "campaign")])])
add("mc-resume-complete", "resume", MC + ["--trials", "3", "--out", "mcdir", "--resume"], "error|ok", any=["--resume", "mcdir"],
    setup=[("copy", "{fx:mc3}/mc", "mcdir")], keep_or_whole=[("mcdir", "campaign")],
    checks=[("same", "mcdir/routes.csv", "{fx:mc3}/mc/routes.csv")])
add("mc-resume-edited-errors", "resume", slow=True, setup=[w("my_errors.yaml", ERRORS)], steps=[
    step(MC + ["--trials", "3", "--jobs", "1", "--errors-file", "my_errors.yaml", "--out", "mcdir"], "killed",
         kill={"when": {"stderr_re": r"\b1/3 trials", "file_lines": ["mcdir/trials.csv", 2], "or_after": 6}, "sig": "KILL",
               "target": "group"}),
    {"do": ("write", "my_errors.yaml", mutate(ERRORS, ("lux: [750, 750]", "lux: [700, 700]")))},
    step(MC + ["--trials", "3", "--jobs", "1", "--errors-file", "my_errors.yaml", "--out", "mcdir", "--resume"], "error",
         any=["my_errors.yaml", "--errors-file", "errors"], preserve=["mcdir/trials.csv", "mcdir/routes.csv"])])
add("mc-resume-errors-comment-only", "resume", slow=True, setup=[w("my_errors.yaml", ERRORS)], steps=[
    step(MC + ["--trials", "2", "--jobs", "1", "--errors-file", "my_errors.yaml", "--out", "mcdir"], "killed",
         kill={"when": {"stderr_re": r"\b1/2 trials", "file_lines": ["mcdir/trials.csv", 2], "or_after": 6}, "sig": "KILL",
               "target": "group"}),
    {"do": ("write", "my_errors.yaml", mutate(ERRORS, ("lux: [750, 750]", "lux: [750, 750]  # same value, new comment")))},
    step(MC + ["--trials", "2", "--jobs", "1", "--errors-file", "my_errors.yaml", "--out", "mcdir", "--resume"], "error|ok",
         any=["my_errors.yaml", "--errors-file", "errors"], checks=[("valid", "mcdir", "campaign")])],
    note="a comment-only edit: refusing (hash of the bytes) or resuming (hash of the values) are both within the spec")
# kills
add("mc-kill-parent-orphans", "kill", slow=True, steps=[
    step(MC + ["--trials", "3", "--jobs", "2", "--out", "mcdir"], "killed",
         kill={"when": {"stderr_re": r"montecarlo: 3 trials", "file": "mcdir/trials.csv", "or_after": 2.0, "delay": 0.5},
               "sig": "KILL", "target": "parent", "orphans": True, "grace": 5}),
    step(MC + ["--trials", "3", "--jobs", "2", "--out", "mcdir", "--resume"], "ok",
         checks=[("same", "mcdir/routes.csv", "{fx:mc3}/mc/routes.csv"), ("valid", "mcdir", "campaign")])])
add("mc-kill-group-resume", "kill", slow=True, steps=[
    step(MC + ["--trials", "3", "--jobs", "1", "--out", "mcdir"], "killed",
         kill={"when": {"stderr_re": r"\b1/3 trials", "file_lines": ["mcdir/trials.csv", 2], "or_after": 6}, "sig": "KILL",
               "target": "group"}, checks=[("no_torn", "mcdir")]),
    step(MC + ["--trials", "3", "--jobs", "2", "--out", "mcdir", "--resume"], "ok",
         checks=[("same", "mcdir/routes.csv", "{fx:mc3}/mc/routes.csv"), ("valid", "mcdir", "campaign")])])
add("mc-sigint-group", "kill", slow=True, steps=[
    step(MC + ["--trials", "3", "--jobs", "2", "--out", "mcdir"], "killed",
         kill={"when": {"stderr_re": r"montecarlo: 3 trials", "or_after": 2.0, "delay": 1.0}, "sig": "INT", "target": "group",
               "orphans": True, "grace": 10}),
    step(MC + ["--trials", "3", "--jobs", "2", "--out", "mcdir", "--resume"], "ok",
         checks=[("same", "mcdir/routes.csv", "{fx:mc3}/mc/routes.csv")])])
add("mc-sigterm-parent", "kill", slow=True, steps=[
    step(MC + ["--trials", "3", "--jobs", "2", "--out", "mcdir"], "killed",
         kill={"when": {"stderr_re": r"montecarlo: 3 trials", "or_after": 2.0, "delay": 0.5}, "sig": "TERM", "target": "parent",
               "orphans": True, "grace": 10})])
add("mc-two-at-once", "concurrency", slow=True, steps=[
    step(MC + ["--trials", "2", "--jobs", "1", "--out", "mcdir"], "ok", bg="A",
         ready={"stderr_re": r"montecarlo: 2 trials", "file": "mcdir", "or_after": 2.0, "delay": 0.5}),
    step(MC + ["--trials", "2", "--jobs", "1", "--out", "mcdir"], "error", any=["mcdir", "--out", "running", "campaign"]),
    step(MC + ["--trials", "2", "--jobs", "1", "--out", "mcdir", "--resume"], "error", any=["mcdir", "--out", "running", "campaign"]),
    {"join": "A", "expect": "ok", "checks": [("valid", "mcdir", "campaign")]}])

# ======================================================================= report
MCF = [("copy", "{fx:mc3}/mc", "mcdir")]
add("report-ok", "ok", ["mearm", "report", "mcdir"], "ok", setup=MCF, checks=[("valid", "mcdir", "campaign")])
add("report-dir-missing", "file-missing", ["mearm", "report", "nothere"], "error", token="nothere", checks=[("absent", "nothere")])
add("report-dir-is-file", "file-wrongkind", ["mearm", "report", "afile"], "error", token="afile", setup=[w("afile", "x\n")], preserve=["afile"])
add("report-dir-empty", "file-empty", ["mearm", "report", "mcdir"], "error", token="mcdir", setup=[("mkdir", "mcdir")])
add("report-dir-user-files", "out-policy", ["mearm", "report", "userdir"], "error", token="userdir", setup=user_files("userdir"),
    preserve=["userdir"])
add("report-sort-result", "out-policy", ["mearm", "report", "sortdir"], "error", token="sortdir", setup=EARLIER, preserve=["sortdir"])
add("report-no-routes", "campaign-csv", ["mearm", "report", "mcdir"], "error", token="routes.csv",
    setup=MCF + [("rm", "mcdir/routes.csv")])
add("report-no-trials", "campaign-csv", ["mearm", "report", "mcdir"], "error", token="trials.csv",
    setup=MCF + [("rm", "mcdir/trials.csv")])
add("report-routes-empty", "campaign-csv", ["mearm", "report", "mcdir"], "error", token="routes.csv",
    setup=MCF + [w("mcdir/routes.csv", "")])
add("report-trials-empty", "campaign-csv", ["mearm", "report", "mcdir"], "error", token="trials.csv",
    setup=MCF + [w("mcdir/trials.csv", "")])
add("report-header-only", "campaign-csv", ["mearm", "report", "mcdir"], "error|fail", any=["trials.csv", "routes.csv", "trials", "Weibull"],
    setup=MCF + [("mc_cut", "mcdir", 0, None)])
add("report-routes-torn", "campaign-csv", ["mearm", "report", "mcdir"], "error", token="routes.csv",
    setup=MCF + [("tear", "mcdir/routes.csv")])
add("report-trials-torn", "campaign-csv", ["mearm", "report", "mcdir"], "error", token="trials.csv",
    setup=MCF + [("tear", "mcdir/trials.csv")])
add("report-routes-binary", "file-binary", ["mearm", "report", "mcdir"], "error", token="routes.csv",
    setup=MCF + [w("mcdir/routes.csv", GARBAGE)])
add("report-trials-png", "file-png", ["mearm", "report", "mcdir"], "error", token="trials.csv",
    setup=MCF + [w("mcdir/trials.csv", SMALL_PNG)])
for label, col, val in [("err-nan", "err_xyz_cm", "nan"), ("err-1e309", "err_xyz_cm", "1e309"), ("err-word", "err_xyz_cm", "abc"),
                        ("err-negative", "err_xyz_cm", "-0.5"), ("success-2", "success", "2"), ("iter-negative", "iterations", "-4"),
                        ("trial-index-99", "trial", "99"), ("step-bogus", "step", "drop")]:
    add("report-routes-" + label, "campaign-csv", ["mearm", "report", "mcdir"], "error", token=["routes.csv", col],
        setup=MCF + [("csv_set", "mcdir/routes.csv", 2, col, val)])
for label, col, val in [("picked-nan", "picked", "nan"), ("objects-negative", "objects", "-12"),
                        ("routes-word", "routes", "many"), ("seed-huge", "seed", "99999999999999999999999")]:
    add("report-trials-" + label, "campaign-csv", ["mearm", "report", "mcdir"], "error", token=["trials.csv", col],
        setup=MCF + [("csv_set", "mcdir/trials.csv", 1, col, val)])
add("report-routes-missing-column", "campaign-csv", ["mearm", "report", "mcdir"], "error", token=["routes.csv", "err_xyz_cm"],
    setup=MCF + [("csv_drop", "mcdir/routes.csv", "err_xyz_cm")])
add("report-routes-unknown-column", "campaign-csv", ["mearm", "report", "mcdir"], "error", token=["routes.csv", "mood"],
    setup=MCF + [("csv_add", "mcdir/routes.csv", "mood", "happy")])
add("report-two-campaigns", "campaign-csv", ["mearm", "report", "mcdir"], "error", any=["routes.csv", "trials.csv"],
    setup=MCF + [("copy", "{fx:mc3b}/mc/routes.csv", "mcdir/routes.csv")],
    note="trials.csv of seed 1, routes.csv of seed 2, same trial count")
add("report-two-campaigns-trials", "campaign-csv", ["mearm", "report", "mcdir"], "error", any=["routes.csv", "trials.csv"],
    setup=MCF + [("copy", "{fx:mc3b}/mc/trials.csv", "mcdir/trials.csv")])
add("report-readonly", "out-path", ["mearm", "report", "ro/mcdir"], "error|fail",
    any=["ro/mcdir", "summary.json", "report.html", "plots"], setup=[("tmpfs", "ro", {"size": "1m"}), ("copy", "{fx:mc3}/mc", "ro/mcdir"),
                                                                 ("remount_ro", "ro")])
add("report-full-disk", "disk-full", ["mearm", "report", "full/mcdir"], "error|fail",
    any=["full/mcdir", "summary.json", "report.html", "plots", ".png", ".dat"],
    setup=[("tmpfs", "full", {"size": "256k"}), ("copy", "{fx:mc3}/mc/trials.csv", "full/mcdir/trials.csv"),
           ("copy", "{fx:mc3}/mc/routes.csv", "full/mcdir/routes.csv"), ("copy", "{fx:mc3}/mc/campaign.json", "full/mcdir/campaign.json"),
           ("fill", "full")], checks=[("no_torn", "full")])
add("report-full-disk-keeps-summary", "disk-full", ["mearm", "report", "full/mcdir"], "error|fail|ok",
    any=["full/mcdir", "summary.json", "report.html", "plots", ".png", ".dat"],
    setup=[("tmpfs", "full", {"size": "256k"}), ("copy", "{fx:mc3}/mc", "full/mcdir"), ("fill", "full")],
    keep_or_whole=[("full/mcdir/summary.json", "json"), ("full/mcdir/report.html", "html")], checks=[("no_torn", "full")])

# ======================================================================= calibrate
for v, label in [("1e-9", "1e-9"), ("0", "zero"), ("-1", "neg"), ("nan", "nan"), ("inf", "inf"), ("1e309", "1e309"),
                 ("", "empty")]:
    add("calibrate-step-" + label, "cli-number", ["mearm", "calibrate", "--joint", "base", "--from", "80", "--to", "100",
                                                  "--step", v, "--dwell", "0.1"], "error", token="--step", timeout=8)
for v, label in [("1e308", "1e308"), ("0", "zero"), ("-1", "neg"), ("nan", "nan"), ("inf", "inf"), ("", "empty")]:
    add("calibrate-dwell-" + label, "cli-number", ["mearm", "calibrate", "--joint", "base", "--from", "80", "--to", "100",
                                                   "--step", "10", "--dwell", v], "error", token="--dwell", timeout=8)
add("calibrate-from-nan", "cli-number", ["mearm", "calibrate", "--from", "nan", "--to", "100", "--dwell", "0.1"], "error",
    token="--from", timeout=8)
add("calibrate-from-outside", "cli-number", ["mearm", "calibrate", "--from", "500", "--to", "510", "--dwell", "0.1"], "error",
    token="--from", timeout=8)
add("calibrate-to-outside", "cli-number", ["mearm", "calibrate", "--from", "80", "--to", "-500", "--dwell", "0.1"], "error",
    token="--to", timeout=8)
add("calibrate-from-only", "cli-parse", ["mearm", "calibrate", "--from", "80"], "error", any=["--from", "--to"])
add("calibrate-joint-bogus", "cli-string", ["mearm", "calibrate", "--joint", "wrist"], "error", token="--joint")
add("calibrate-joint-empty", "cli-string", ["mearm", "calibrate", "--joint", ""], "error", token="--joint")
add("calibrate-backend-bogus", "cli-string", ["mearm", "calibrate", "--backend", "sim"], "error", token="--backend")
add("calibrate-serial-no-port", "port", ["mearm", "calibrate", "--backend", "serial"], "error", token="--port")
add("calibrate-port-missing", "port", ["mearm", "calibrate", "--backend", "serial", "--port", "nothere", "--from", "80",
                                       "--to", "90", "--dwell", "0.1"], "error|fail", token="nothere", timeout=8)
add("calibrate-port-regular-file", "port", ["mearm", "calibrate", "--backend", "serial", "--port", "pfile", "--from", "80",
                                            "--to", "90", "--dwell", "0.1"], "error", token="pfile",
    setup=[w("pfile", "x\n")], preserve=["pfile"], timeout=8)
add("calibrate-port-dir", "port", ["mearm", "calibrate", "--backend", "serial", "--port", "pdir", "--from", "80", "--to", "90",
                                   "--dwell", "0.1"], "error", token="pdir", setup=[("mkdir", "pdir")], timeout=8)
add("calibrate-port-silent-pty", "port", ["mearm", "calibrate", "--backend", "serial", "--port", "ttyfake", "--from", "80",
                                          "--to", "90", "--dwell", "0.1"], "fail", any=["ttyfake", "HELLO", "board"],
    setup=[("pty", "ttyfake")], timeout=40, note="nothing answers on the pty: a bounded wait, then exit 1")
for suffix in ["missing", "dir", "empty", "binary"]:
    acts = dict(bad_file_variants("my_servocal.yaml", SERVO_CAL))[suffix]
    add("calibrate-servocal-" + suffix, "file-" + suffix, CALIB + ["--servo-calibration", "my_servocal.yaml"], "error", token="my_servocal.yaml",
        setup=acts)
add("calibrate-ok", "ok", CALIB + ["--out", "c.csv"], "ok", checks=[("valid", "c.csv", "csv")])
add("calibrate-out-onto-dir", "out-path", CALIB + ["--out", "cdir"], "error", any=["--out", "cdir"], setup=[("mkdir", "cdir")],
    preserve=["cdir"])
add("calibrate-out-missing-parent", "out-path", CALIB + ["--out", "no/c.csv"], "error|ok", any=["--out", "no/c.csv"],
    checks=[("absent_or_valid", "no/c.csv", "csv")])
add("calibrate-out-readonly", "out-path", CALIB + ["--out", "ro/c.csv"], "error", any=["--out", "ro/c.csv"],
    setup=[("tmpfs", "ro", {"ro": True})])
add("calibrate-out-full-disk", "disk-full", CALIB + ["--out", "full/c.csv"], "error|fail", any=["--out", "full/c.csv"],
    setup=[("tmpfs", "full", {"fill": True})], checks=[("absent_or_valid", "full/c.csv", "csv")])
add("calibrate-out-preserved-on-bad-step", "preserve", ["mearm", "calibrate", "--step", "0", "--out", "c.csv"], "error",
    token="--step", setup=[w("c.csv", "joint,command_deg\nbase,80\n")], keep_or_whole=[("c.csv", "csv")])

# ======================================================================= calibrate-camera
CC = ["mearm", "calibrate-camera", "--camera", "frame.png", "--out", "my_cam.yaml"]
add("calcam-ok", "ok", CC, "ok", setup=detect_setup(), checks=[("valid", "my_cam.yaml", "yaml")])
add("calcam-ok-replace", "ok", CC, "ok", setup=detect_setup(w("my_cam.yaml", "old: 1\n")), checks=[("valid", "my_cam.yaml", "yaml")])
add("calcam-nothing", "cli-parse", ["mearm", "calibrate-camera", "--out", "my_cam.yaml"], "error", any=["--chessboard", "--camera"],
    checks=[("absent", "my_cam.yaml")])
for v, label in [("9x", "no-rows"), ("0x0", "zero"), ("axb", "words"), ("-3x6", "negative"), ("100000x100000", "huge"),
                 ("9x6x2", "three"), ("", "empty"), ("1x1", "one")]:
    add("calcam-corners-" + label, "cli-string", ["mearm", "calibrate-camera", "--chessboard", "boards", "--corners", v,
                                                  "--out", "my_cam.yaml"], "error", token="--corners",
        setup=[("mkdir", "boards"), w("boards/v1.png", chessboard())], checks=[("absent", "my_cam.yaml")], timeout=8)
for v, label in [("0", "zero"), ("-1", "neg"), ("nan", "nan"), ("inf", "inf"), ("1e309", "1e309"), ("", "empty")]:
    add("calcam-square-" + label, "cli-number", ["mearm", "calibrate-camera", "--chessboard", "boards", "--square-cm", v,
                                                 "--out", "my_cam.yaml"], "error", token="--square-cm",
        setup=[("mkdir", "boards"), w("boards/v1.png", chessboard())], checks=[("absent", "my_cam.yaml")])
for v, label in [("nan", "nan"), ("-1", "neg"), ("60", "above-camera")]:
    add("calcam-height-" + label, "cli-number", CC + ["--object-height-cm", v], "error", token="--object-height-cm",
        setup=detect_setup(), checks=[("absent", "my_cam.yaml")])
add("calcam-chessboard-missing", "file-missing", ["mearm", "calibrate-camera", "--chessboard", "boards", "--out", "my_cam.yaml"], "error",
    token="boards")
add("calcam-chessboard-file", "file-wrongkind", ["mearm", "calibrate-camera", "--chessboard", "boards", "--out", "my_cam.yaml"], "error",
    token="boards", setup=[w("boards", chessboard())])
add("calcam-chessboard-empty-dir", "file-empty", ["mearm", "calibrate-camera", "--chessboard", "boards", "--out", "my_cam.yaml"], "error",
    token="boards", setup=[("mkdir", "boards")])
add("calcam-chessboard-garbage", "file-binary", ["mearm", "calibrate-camera", "--chessboard", "boards", "--out", "my_cam.yaml"], "error",
    token="boards", setup=[("mkdir", "boards"), w("boards/a.png", GARBAGE), w("boards/b.png", GARBAGE[:100])])
add("calcam-chessboard-blank", "image", ["mearm", "calibrate-camera", "--chessboard", "boards", "--out", "my_cam.yaml"], "error|fail",
    any=["boards", "found in 0"], setup=[("mkdir", "boards")] + [w("boards/v%d.png" % i, BLANK_640) for i in range(3)], checks=[("absent", "my_cam.yaml")])
add("calcam-chessboard-mixed-sizes", "image", ["mearm", "calibrate-camera", "--chessboard", "boards", "--out", "my_cam.yaml"],
    "error|fail", token="boards", setup=[("mkdir", "boards"), w("boards/v1.png", chessboard()), w("boards/v2.png", chessboard(320, 240, 20))],
    checks=[("absent", "my_cam.yaml")])
add("calcam-camera-missing", "file-missing", ["mearm", "calibrate-camera", "--camera", "nothere.png", "--out", "my_cam.yaml"], "error",
    token="nothere.png")
add("calcam-camera-garbage", "image", ["mearm", "calibrate-camera", "--camera", "g.png", "--out", "my_cam.yaml"], "error",
    token="g.png", setup=[w("g.png", GARBAGE)])
add("calcam-camera-wrong-size", "image", ["mearm", "calibrate-camera", "--camera", "s.png", "--out", "my_cam.yaml"], "error",
    token="s.png", setup=[w("s.png", FRAME_320)])
add("calcam-camera-blank", "image", ["mearm", "calibrate-camera", "--camera", "b.png", "--out", "my_cam.yaml"], "error|fail",
    any=["b.png", "matched", "no objects"], setup=[w("b.png", BLANK_640)], checks=[("absent", "my_cam.yaml")])
add("calcam-camera-empty-dir", "image", ["mearm", "calibrate-camera", "--camera", "cdir", "--out", "my_cam.yaml"], "error",
    token="cdir", setup=[("mkdir", "cdir")])
add("calcam-out-onto-dir", "out-path", ["mearm", "calibrate-camera", "--camera", "frame.png", "--out", "odir"], "error",
    any=["--out", "odir"], setup=detect_setup(("mkdir", "odir")), preserve=["odir"])
add("calcam-out-missing-parent", "out-path", ["mearm", "calibrate-camera", "--camera", "frame.png", "--out", "no/c.yaml"],
    "error|ok", any=["--out", "no/c.yaml"], setup=detect_setup(), checks=[("absent_or_valid", "no/c.yaml", "yaml")])
add("calcam-out-readonly", "out-path", ["mearm", "calibrate-camera", "--camera", "frame.png", "--out", "ro/c.yaml"], "error",
    any=["--out", "ro/c.yaml"], setup=detect_setup(("tmpfs", "ro", {"ro": True})))
add("calcam-out-full-disk", "disk-full", ["mearm", "calibrate-camera", "--camera", "frame.png", "--out", "full/c.yaml"],
    "error|fail", any=["--out", "full/c.yaml"], setup=detect_setup(("tmpfs", "full", {"fill": True})),
    checks=[("absent_or_valid", "full/c.yaml", "yaml")])
add("calcam-out-preserved-on-bad-input", "preserve", ["mearm", "calibrate-camera", "--camera", "frame.png", "--guess", "my_guess.yaml",
                                                      "--out", "my_cam.yaml"], "error", token="my_guess.yaml",
    setup=detect_setup(w("my_cam.yaml", CAL), w("my_guess.yaml", mutate(CAL, ("fx_px: 831.5", "fx_px: 0")))),
    keep_or_whole=[("my_cam.yaml", "yaml")])
add("calcam-out-full-disk-keeps-earlier", "disk-full", ["mearm", "calibrate-camera", "--camera", "frame.png",
                                                        "--out", "full/c.yaml"], "error|fail|ok",
    any=["--out", "full/c.yaml"], setup=detect_setup(("tmpfs", "full", {"size": "64k"}), w("full/c.yaml", CAL), ("fill", "full")),
    keep_or_whole=[("full/c.yaml", "yaml")])

# ======================================================================= board
for v, label in [("nan", "nan"), ("-1", "neg"), ("inf", "inf"), ("1e309", "1e309"), ("abc", "word"), ("", "empty")]:
    add("board-seconds-" + label, "cli-number", ["mearm", "board", "--firmware", "{fw}", "--seconds", v], "error",
        token="--seconds", timeout=6)
add("board-ok", "ok", ["mearm", "board", "--firmware", "{fw}", "--seconds", "0.5", "--link", "uno"], "ok",
    checks=[("absent", "uno")], note="the link is removed when the board stops")
add("board-link-onto-user-file", "out-policy", ["mearm", "board", "--firmware", "{fw}", "--seconds", "0.5", "--link", "notes.txt"],
    "error", any=["--link", "notes.txt"], setup=[w("notes.txt", "mine\n")], preserve=["notes.txt"])
add("board-link-onto-dir", "out-policy", ["mearm", "board", "--firmware", "{fw}", "--seconds", "0.5", "--link", "ldir"],
    "error", any=["--link", "ldir"], setup=[("mkdir", "ldir"), w("ldir/x", "mine\n")], preserve=["ldir"])
add("board-link-missing-parent", "out-path", ["mearm", "board", "--firmware", "{fw}", "--seconds", "0.5", "--link", "no/uno"],
    "error", any=["--link", "no/uno"])
add("board-link-stale-symlink", "out-policy", ["mearm", "board", "--firmware", "{fw}", "--seconds", "0.5", "--link", "uno"],
    "error|ok", any=["--link", "uno"], setup=[("symlink", "/dev/pts/999999", "uno")])
add("board-sigint", "kill", slow=True, steps=[
    step(["mearm", "board", "--firmware", "{fw}", "--link", "uno"], "killed",
         kill={"when": {"stdout_re": "board", "or_after": 1.0, "delay": 0.5}, "sig": "INT", "target": "group", "grace": 5},
         checks=[("absent", "uno")])])

# ======================================================================= mearm-view (under xvfb-run)
for v, label in [("-1", "neg"), ("nan", "nan"), ("abc", "word"), ("1e309", "1e309"), ("2147483648", "int-overflow"),
                 ("", "empty")]:
    add("view-frames-" + label, "cli-number", ["mearm-view", "--frames", v], "error", token="--frames", timeout=8)
add("view-scene-missing", "file-missing", ["mearm-view", "--scene", "nothere.xml", "--frames", "1"], "error", token="nothere.xml")
add("view-scene-garbage", "file-binary", ["mearm-view", "--scene", "my_scene.xml", "--frames", "1"], "error", token="my_scene.xml",
    setup=[w("my_scene.xml", GARBAGE)])
add("view-scene-dir", "file-dir", ["mearm-view", "--scene", "sdir", "--frames", "1"], "error", token="sdir", setup=[("mkdir", "sdir")])
add("view-layout-2000", "layout-json", ["mearm-view", "--layout", "my_layout.json", "--frames", "1"], "error",
    token="my_layout.json", setup=[w("my_layout.json", _many(2000, 4, True))], timeout=40)
add("view-camera-bogus", "cli-string", ["mearm-view", "--camera", "ceiling", "--frames", "1"], "error", any=["--camera", "ceiling"])
add("view-camera-empty", "cli-string", ["mearm-view", "--camera", "", "--frames", "1"], "error", token="--camera")
add("view-screenshot-no-frames", "cli-parse", ["mearm-view", "--screenshot", "s.png"], "error", any=["--screenshot", "--frames"],
    timeout=8)
add("view-screenshot-onto-dir", "out-path", ["mearm-view", "--frames", "2", "--screenshot", "sdir"], "error",
    any=["--screenshot", "sdir"], setup=[("mkdir", "sdir")])
add("view-screenshot-missing-parent", "out-path", ["mearm-view", "--frames", "2", "--screenshot", "no/s.png"], "error|ok",
    any=["--screenshot", "no/s.png"], checks=[("absent_or_valid", "no/s.png", "png")])
add("view-screenshot-full-disk", "disk-full", ["mearm-view", "--frames", "2", "--screenshot", "full/s.png"], "error|fail",
    any=["--screenshot", "full/s.png"], setup=[("tmpfs", "full", {"fill": True})], checks=[("absent_or_valid", "full/s.png", "png")])
add("view-screenshot-small-disk", "disk-full", ["mearm-view", "--frames", "2", "--screenshot", "full/s.png"], "error|fail",
    any=["--screenshot", "full/s.png"], setup=[("tmpfs", "full", {"size": "16k"})],
    checks=[("absent_or_valid", "full/s.png", "png")])
add("view-ok", "ok", ["mearm-view", "--frames", "2", "--screenshot", "s.png"], "ok", checks=[("valid", "s.png", "png")])
add("view-ok-layout", "ok", ["mearm-view", "--layout", "one.json", "--camera", "free", "--frames", "2"], "ok",
    setup=[w("one.json", ONE_JSON)])
add("view-no-display", "env", ["mearm-view", "--frames", "1"], "error|fail", any=["display"], xvfb=False,
    note="no xvfb and no DISPLAY: one line saying so")

# ======================================================================= mearm-panel (under xvfb-run)
PANEL_OK = "start: click Connect\nconnected: click Start\nend: screenshot s\n"
add("panel-script-missing", "file-missing", ["mearm-panel", "--script", "none.txt", "--out", "o"], "error",
    token=["none.txt", "cannot be read"])
add("panel-script-dir", "file-dir", ["mearm-panel", "--script", "sdir", "--out", "o"], "error", token="sdir",
    setup=[("mkdir", "sdir")])
add("panel-script-binary", "file-binary", ["mearm-panel", "--script", "s.txt", "--out", "o"], "error", token="s.txt",
    setup=[("write", "s.txt", b"start: quit\n\x00\xff\xfe")])
add("panel-script-huge", "file-huge", ["mearm-panel", "--script", "s.txt", "--out", "o"], "error",
    token=["s.txt", "1 MiB"], setup=[("write", "s.txt", "start: quit\n" * 100000)])
add("panel-script-wall-time", "script", ["mearm-panel", "--script", "s.txt", "--out", "o"], "error",
    token=["s.txt:1", "not a trigger"], setup=[("write", "s.txt", "after 2 seconds: quit\n")])
add("panel-script-route-nan", "script", ["mearm-panel", "--script", "s.txt", "--out", "o"], "error",
    token=["s.txt:1", "after route"], setup=[("write", "s.txt", "after route nan: quit\n")])
add("panel-script-shot-traversal", "script", ["mearm-panel", "--script", "s.txt", "--out", "o"], "error",
    token=["s.txt:1", "screenshot"], setup=[("write", "s.txt", "start: screenshot ../../x\n")])
add("panel-script-empty", "file-empty", ["mearm-panel", "--script", "s.txt", "--out", "o"], "error",
    token=["s.txt", "no steps"], setup=[("write", "s.txt", "")])
add("panel-out-file", "out-path", ["mearm-panel", "--script", "s.txt", "--out", "f"], "error", token="--out",
    setup=[("write", "s.txt", PANEL_OK), ("write", "f", "x")], preserve=["f"])
add("panel-out-foreign", "out-path", ["mearm-panel", "--script", "s.txt", "--out", "o"], "error", token="--out",
    setup=[("write", "s.txt", PANEL_OK), ("mkdir", "o"), ("write", "o/mine.txt", "keep")], preserve=["o/mine.txt"])
for label, v in (("neg", "-1"), ("nan", "nan"), ("five", "5")):
    add("panel-pace-" + label, "cli-number", ["mearm-panel", "--pace", v, "--script", "s.txt", "--out", "o"], "error",
        token="--pace", setup=[("write", "s.txt", PANEL_OK)])
for label, v in (("nan", "nan"), ("inf", "inf"), ("zero", "0")):
    add("panel-fps-cap-" + label, "cli-number", ["mearm-panel", "--fps-cap", v, "--script", "s.txt", "--out", "o"],
        "error", token="--fps-cap", setup=[("write", "s.txt", PANEL_OK)])
add("panel-max-frames-0", "cli-number", ["mearm-panel", "--max-frames", "0", "--script", "s.txt", "--out", "o"], "error",
    token="--max-frames", setup=[("write", "s.txt", PANEL_OK)])
add("panel-backend-bogus", "cli-string", ["mearm-panel", "--backend", "uno", "--script", "s.txt", "--out", "o"], "error",
    token="--backend", setup=[("write", "s.txt", PANEL_OK)])
add("panel-no-display", "env", ["mearm-panel", "--script", "s.txt", "--out", "o"], "error", any=["display"], xvfb=False,
    setup=[("write", "s.txt", PANEL_OK)], note="no xvfb and no DISPLAY: one line saying so")
add("panel-scene-missing", "file-missing", ["mearm-panel", "--scene", "nothere.xml", "--script", "s.txt", "--out", "o"],
    "fail", token=["s.txt:2", "never came"], setup=[("write", "s.txt", PANEL_OK)], timeout=60,
    note="the trial's own error is shown in the window; the script waiting for it fails naming its step")
add("panel-ok", "ok", ["mearm-panel", "--layout", "one.json", "--script", "s.txt", "--out", "o"], "ok",
    setup=[("write", "one.json", ONE_JSON), ("write", "s.txt", PANEL_OK)], timeout=120,
    checks=[("valid", "o/s.png", "png"), ("valid", "o/trial/trial.json", "json")])
add("panel-out-full-disk", "disk-full", ["mearm-panel", "--layout", "one.json", "--script", "s.txt", "--out", "full/o"],
    "error|fail", any=["full/o", "screenshot", "never came"],
    setup=[("write", "one.json", ONE_JSON), ("write", "s.txt", "start: screenshot s\n"), ("tmpfs", "full", {"size": "64k"})],
    checks=[("absent_or_valid", "full/o/s.png", "png")], timeout=60)
add("panel-via-mearm", "cli-parse", ["mearm", "panel", "--script", "none.txt"], "error", token="cannot be read")
# sort serving a front end: its descriptors and pace checked before anything runs
for label, argv in (("events-stdout", ["--events-fd", "1"]), ("events-closed", ["--events-fd", "77"]),
                    ("commands-alone", ["--commands-fd", "0"]), ("pace-inf", ["--pace", "inf"]),
                    ("pace-neg", ["--pace", "-3"])):
    add("sort-serve-" + label, "cli-number", ["mearm", "sort", "--out", "o"] + argv, "error",
        any=["--events-fd", "--commands-fd", "--pace"])

# ======================================================================= slices and merge
for v, label in [("5:3", "reversed"), ("3", "one-number"), (":", "colon"), ("a:b", "words"), ("0:0", "empty"),
                 ("-1:2", "neg"), ("0:4", "past-end"), ("1e9:2e9", "float"), ("", "blank"), ("0:1:2", "three"),
                 ("99999999:100000000", "huge"), ("nan:inf", "nan")]:
    add("mc-range-" + label, "cli-number", MC + ["--trials", "3", "--trials-range", v, "--out", "mcdir"], "error",
        token="--trials-range", checks=[("absent", "mcdir")])
add("merge-no-slices", "cli-parse", ["mearm", "merge", "--out", "m"], "error", any=["slices", "required"],
    checks=[("absent", "m")])
add("merge-whole-campaign", "merge", ["mearm", "merge", "mcdir", "--out", "m"], "error", any=["mcdir", "not a slice"],
    setup=[("copy", "{fx:mc3}/mc", "mcdir")], preserve=["mcdir"], checks=[("absent", "m")])
add("merge-missing-folder", "merge", ["mearm", "merge", "nothere", "--out", "m"], "error", token="nothere",
    checks=[("absent", "m")])
add("merge-a-file", "merge", ["mearm", "merge", "afile", "--out", "m"], "error", token="afile", setup=[w("afile", "x\n")],
    checks=[("absent", "m")])
add("merge-garbage-campaign-json", "merge", ["mearm", "merge", "s0", "--out", "m"], "error", token="campaign.json",
    setup=[("copy", "{fx:sl0}/s", "s0"), w("s0/campaign.json", GARBAGE[:300])], checks=[("absent", "m")])
add("merge-slice-json-wrong-kind", "merge", ["mearm", "merge", "s0", "--out", "m"], "error", token="slice",
    setup=[("copy", "{fx:sl0}/s", "s0"), w("s0/campaign.json", '{"seed": 1, "slice": {"trials": "3", "first": 0, "end": 1.5}}')],
    checks=[("absent", "m")])
add("merge-slice-twice", "merge", ["mearm", "merge", "s0", "s0", "--out", "m"], "error", token="in both",
    setup=[("copy", "{fx:sl0}/s", "s0")], checks=[("absent", "m")])
add("merge-short", "merge", ["mearm", "merge", "s0", "--out", "m"], "error", any=["1..2", "no slice"],
    setup=[("copy", "{fx:sl0}/s", "s0")], checks=[("absent", "m")])
add("merge-out-user-files", "out-policy", ["mearm", "merge", "s0", "--out", "userdir"], "error", any=["--out", "userdir"],
    setup=[("copy", "{fx:sl0}/s", "s0"), ("rm", "s0/campaign.json"), w("s0/campaign.json", '{"slice": {"trials": 1, "first": 0, "end": 1}}')]
    + user_files("userdir"), preserve=["userdir"])

# ======================================================================= sweep
SW = ["mearm", "sweep", "--trials", "1", "--out", "swdir"]
for v, label, tok in [("nothing.x=1", "unknown-file", "nothing.x"), ("errors.profiles=1", "a-group", "errors.profiles"),
                      ("arm.ik.solver=1", "a-name", "arm.ik.solver"), ("arm.ik.kp", "no-values", "arm.ik.kp"),
                      ("arm.ik.kp=", "empty-value", "arm.ik.kp"), ("arm.ik.kp=1,,2", "empty-between", "arm.ik.kp"),
                      ("arm.ik.kp=nan", "nan", "nan"), ("arm.ik.kp=1e309", "1e309", "1e309"),
                      ("arm.ik.kp=0x10", "hex", "arm.ik.kp"), ("arm.dh[9].a_cm=1", "index-past", "arm.dh[9]"),
                      ("arm.dh[-1].a_cm=1", "index-neg", "arm.dh[-1]"), ("=1", "no-name", "--param"),
                      ("arm.ik.max_iterations=-5", "loader-refuses", "max_iterations"),
                      ("errors.profiles.paper.lux[0]=2000", "lux-above-hi", "lux"),
                      ("arm.dh[1].a_cm=-3", "dh-negative", "a_cm")]:
    add("sweep-param-" + label, "cli-string", SW + ["--param", v], "error", token=tok, checks=[("absent", "swdir")])
add("sweep-param-twice", "cli-string", SW + ["--param", "arm.ik.kp=0.1", "--param", "arm.ik.kp=0.2"], "error",
    token="twice", checks=[("absent", "swdir")])
add("sweep-no-param", "cli-string", SW, "error", token="--param", checks=[("absent", "swdir")])
add("sweep-grid-huge", "cli-number", SW + ["--param", "arm.ik.kp=" + ",".join(["0.1"] * 101),
                                           "--param", "arm.ik.kd=" + ",".join(["0.01"] * 101)], "error", token="points",
    checks=[("absent", "swdir")])
for v, label in [("arm.ik.kp=1", "not-a-range"), ("arm.ik.kp=2:1", "reversed"), ("arm.ik.kp=nan:1", "nan")]:
    add("sweep-random-" + label, "cli-string", SW + ["--random", "3", "--param", v], "error", token="LO:HI",
        checks=[("absent", "swdir")])
for v, label in [("-1", "neg"), ("100000", "huge"), ("nan", "nan")]:
    add("sweep-random-k-" + label, "cli-number", SW + ["--random", v, "--param", "arm.ik.kp=0:1"], "error", token="--random",
        checks=[("absent", "swdir")])
add("sweep-out-user-files", "out-policy", SW + ["--param", "arm.ik.kp=0.1"], "error", any=["--out", "swdir"],
    setup=user_files("swdir"), preserve=["swdir"])

# ======================================================================= fixtures
# Built once per run by the binary under test, in their own folders; cases copy from them.
FIXTURES = {
    "frame": [["mearm", "render", "--scene", "paper12", "--out", "frame.png", "--truth", "truth.json", "--ids", "ids.png"]],
    "sort1": [("write", "one.json", ONE_JSON), ["mearm", "sort", "--layout", "one.json", "--out", "out"]],
    "rec": [("write", "one.json", ONE_JSON), ["mearm", "sort", "--layout", "one.json", "--record-frames", "rec", "--out", "o"]],
    "mc3": [["mearm", "montecarlo", "--trials", "3", "--jobs", "2", "--seed", "1", "--profile", "nominal", "--out", "mc"]],
    "mc3b": [["mearm", "montecarlo", "--trials", "3", "--jobs", "2", "--seed", "2", "--profile", "nominal", "--out", "mc"]],
    "sl0": [["mearm", "montecarlo", "--trials", "3", "--trials-range", "0:1", "--seed", "1", "--profile", "nominal", "--out", "s"]],
}
