#!/usr/bin/env python3
"""Runs the adversarial corpus (corpus.py) against a `mearm` build and classifies every case.

  python3 tests/adversary/run_corpus.py --mearm build/bin/mearm --mearm-view build/bin/mearm-view \
      --firmware build/firmware/mearm_fw.elf [--jobs 2] [--timeout 60] [--only REGEX] [--fast] [--json OUT]

Each case runs in a fresh temp dir (cwd and HOME), every command in its own process group, killed
as a group at its timeout. Classes (one per case, the worst of its steps):

  clear     bad input / failed run: the right exit code and one clear stderr line with the token
  accepted  a legitimate input: exit 0 (and its outputs whole)
  crash     killed by a signal we did not send, exit >= 128, a sanitizer report, "terminate called",
            "Segmentation fault", "avr_sadly_crashed"
  hang      ran past its timeout (or did not stop after SIGINT/SIGTERM within the grace)
  lost      a preserved file changed, a result torn or half-written, a killed trial's routes gone
  silent    exit 0 on bad input, or an extra check failed (files written before the inputs were
            checked, processes outliving their parent, claimed success without its output)
  unclear   right family but the wrong exit code, more than one stderr line, raw library text,
            or the token missing

Exit status 0 only when every case is clear or accepted. Needs root for the tmpfs cases
(`mount -t tmpfs -o size=64k`) and xvfb-run for mearm-view.
"""

import argparse
import concurrent.futures
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import traceback
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.dont_write_bytecode = True
sys.path.insert(0, str(HERE))
import corpus  # noqa: E402

CLASSES = ["clear", "accepted", "crash", "hang", "lost", "silent", "unclear"]
RANK = {"clear": 0, "accepted": 0, "unclear": 1, "silent": 2, "lost": 3, "hang": 4, "crash": 5}

CRASH_MARKERS = ["ERROR: AddressSanitizer", "ERROR: LeakSanitizer", "runtime error:", "terminate called",
                 "Segmentation fault", "avr_sadly_crashed", "core dumped", "stack-overflow", "double free",
                 "malloc(): ", "free(): "]
RAW_TEXT = [r"std::", r"what\(\)", r"\bsto(i|d|ul|ull|l)\b", r"\[json\.exception", r"yaml-cpp", r"bad conversion",
            r"OpenCV\(", r"cv::Exception", r"filesystem error", r"basic_string", r"\b_M_\w+", r"bad_alloc",
            r"bad_optional_access", r"Could not convert", r"bad_variant_access", r"vector::", r"map::at"]
PROGRESS = [re.compile(r"^\s*\[[#.]+\]\s+\d+/\d+ trials"), re.compile(r"^mearm montecarlo: \d+ trials, seed")]

SIGNALS = {"KILL": signal.SIGKILL, "INT": signal.SIGINT, "TERM": signal.SIGTERM}


class SetupError(Exception):
    pass


# ------------------------------------------------------------------ /proc helpers

def proc_stat(pid):
    """(state, ppid, pgrp, starttime) or None."""
    try:
        with open("/proc/%d/stat" % pid) as f:
            s = f.read()
    except OSError:
        return None
    rest = s[s.rfind(")") + 2:].split()
    return rest[0], int(rest[1]), int(rest[2]), int(rest[19])


def all_pids():
    return [int(p) for p in os.listdir("/proc") if p.isdigit()]


def descendants(root):
    """Every live process below `root` (by ppid), with its starttime."""
    children = {}
    for pid in all_pids():
        st = proc_stat(pid)
        if st:
            children.setdefault(st[1], []).append((pid, st[3]))
    out, todo = [], [root]
    while todo:
        p = todo.pop()
        for c in children.get(p, []):
            out.append(c)
            todo.append(c[0])
    return out


def alive(pid, starttime=None):
    st = proc_stat(pid)
    if not st or st[0] in ("Z", "X"):
        return False
    return starttime is None or st[3] == starttime


def cmdline(pid):
    try:
        with open("/proc/%d/cmdline" % pid, "rb") as f:
            return f.read().replace(b"\0", b" ").decode("utf-8", "replace")
    except OSError:
        return ""


def procs_mentioning(text, exclude=()):
    own = {os.getpid()}
    return [p for p in all_pids() if p not in own and p not in exclude and alive(p) and text in cmdline(p)]


XVFB_CLEANUP_ERROR = "xvfb-run: error: problem while cleaning up temporary directory"
HELPERS = {"Xvfb", "xvfb-run", "xauth"}  # xvfb-run's own processes, gone a moment after it


def comm(pid):
    try:
        with open("/proc/%d/comm" % pid) as f:
            return f.read().strip()
    except OSError:
        return ""


def group_members(pgid):
    out = []
    for pid in all_pids():
        st = proc_stat(pid)
        if st and st[2] == pgid and st[0] not in ("Z", "X") and comm(pid) not in HELPERS:
            out.append(pid)
    return out


def killpg(pgid, sig=signal.SIGKILL):
    try:
        os.killpg(pgid, sig)
    except (ProcessLookupError, PermissionError):
        pass


# ------------------------------------------------------------------ validators

def _csv_ok(data):
    if not data or not data.endswith(b"\n"):
        return False, "empty or no final newline"
    lines = [l for l in data.decode("utf-8", "replace").split("\n") if l.strip() and not l.startswith("#")]
    if not lines:
        return False, "no lines"
    n = lines[0].count(",")
    for i, l in enumerate(lines[1:], 2):
        if l.count(",") != n:
            return False, "line %d has %d fields, header %d" % (i, l.count(",") + 1, n + 1)
    return True, ""


def validate_file(path, kind):
    try:
        data = Path(path).read_bytes()
    except OSError as e:
        return False, "unreadable (%s)" % e.strerror
    if kind == "png":
        ok = data.startswith(b"\x89PNG\r\n\x1a\n") and data.endswith(b"IEND\xaeB`\x82")
        return ok, "" if ok else "not a whole PNG (%d bytes)" % len(data)
    if kind == "json":
        try:
            json.loads(data.decode("utf-8"))
            return True, ""
        except Exception:
            return False, "not whole JSON (%d bytes)" % len(data)
    if kind == "csv":
        return _csv_ok(data)
    if kind == "yaml":
        ok = len(data) > 0 and data.endswith(b"\n")
        return ok, "" if ok else "empty or cut YAML (%d bytes)" % len(data)
    if kind == "html":
        ok = b"</html>" in data.lower()
        return ok, "" if ok else "cut HTML (%d bytes)" % len(data)
    if kind == "mp4":
        ok = len(data) > 1000 and b"ftyp" in data[:64] and b"moov" in data
        return ok, "" if ok else "not a whole MP4 (%d bytes)" % len(data)
    return True, ""


EXT_KIND = {".png": "png", ".json": "json", ".csv": "csv", ".yaml": "yaml", ".yml": "yaml", ".html": "html", ".mp4": "mp4"}


def validate_tree(root, skip=("filler.bin",)):
    """Every file under root whole for its extension; zero-byte files count as torn (but .log)."""
    bad = []
    for p in sorted(Path(root).rglob("*")):
        if not p.is_file() or p.name in skip:
            continue
        if p.stat().st_size == 0 and p.suffix not in (".log",):
            bad.append("%s is empty" % p.relative_to(root))
            continue
        kind = EXT_KIND.get(p.suffix)
        if kind:
            ok, why = validate_file(p, kind)
            if not ok:
                bad.append("%s: %s" % (p.relative_to(root), why))
    return bad


def validate(path, kind):
    """(ok, why) for a file kind or a result folder ('sort_out', 'campaign')."""
    p = Path(path)
    if kind == "sort_out":
        if not p.is_dir():
            return False, "%s is not a folder" % p.name
        for name, k in [("routes.csv", "csv"), ("trial.json", "json"), ("trial.yaml", "yaml")]:
            if not (p / name).exists():
                return False, "%s/%s missing" % (p.name, name)
            ok, why = validate_file(p / name, k)
            if not ok:
                return False, "%s/%s: %s" % (p.name, name, why)
        try:
            routes = json.loads((p / "trial.json").read_text()).get("routes")
            rows = [l for l in (p / "routes.csv").read_text().splitlines()[1:] if l.strip()]
            if isinstance(routes, int) and routes != len(rows):
                return False, "torn set: trial.json says %d routes, routes.csv has %d" % (routes, len(rows))
        except Exception as e:
            return False, "unreadable result (%s)" % e
        return True, ""
    if kind == "campaign":
        if not p.is_dir():
            return False, "%s is not a folder" % p.name
        for name in ["trials.csv", "routes.csv"]:
            if not (p / name).exists():
                return False, "%s/%s missing" % (p.name, name)
            ok, why = validate_file(p / name, "csv")
            if not ok:
                return False, "%s/%s: %s" % (p.name, name, why)
        try:
            t_rows = [l.split(",") for l in (p / "trials.csv").read_text().splitlines()[1:] if l.strip()]
            r_rows = [l.split(",") for l in (p / "routes.csv").read_text().splitlines()[1:] if l.strip()]
            t_idx = [int(r[0]) for r in t_rows]
            r_idx = {int(r[0]) for r in r_rows}
        except Exception as e:
            return False, "campaign CSVs unreadable (%s)" % e
        if t_idx != list(range(len(t_idx))):
            return False, "trials.csv trial numbers %s are not 0..%d once each" % (t_idx[:8], len(t_idx) - 1)
        if not r_idx <= set(t_idx):
            return False, "routes.csv has trials %s that trials.csv lacks" % sorted(r_idx - set(t_idx))[:5]
        bad = validate_tree(p)
        if bad:
            return False, "; ".join(bad[:3])
        return True, ""
    if p.is_dir():
        return False, "%s is a folder" % p.name
    if not p.exists():
        return False, "%s missing" % p.name
    return validate_file(p, kind)


def results_only(snap):
    """A folder's snapshot without the journals of a run (NAME.partial): a run that failed
    keeps the rows it ran there, beside the earlier result, which is what must stay."""
    if snap[0] != "dir":
        return snap
    return ("dir", {k: v for k, v in snap[1].items() if not k.endswith(".partial")})


def snapshot(path):
    p = Path(path)
    if p.is_symlink() or p.is_file():
        try:
            return ("file", p.read_bytes())
        except OSError:
            return ("file", None)
    if p.is_dir():
        d = {}
        for q in sorted(p.rglob("*")):
            if q.is_file():
                try:
                    d[str(q.relative_to(p))] = q.read_bytes()
                except OSError:
                    d[str(q.relative_to(p))] = None
        return ("dir", d)
    return ("absent", None)


def compare(before, after):
    """(class, why) or None when unchanged."""
    if before == after:
        return None
    if before[0] != after[0]:
        return "lost", "was a %s, now %s" % (before[0], after[0])
    if before[0] == "file":
        return "lost", "changed (%s -> %s bytes)" % (len(before[1] or b""), len(after[1] or b""))
    b, a = before[1], after[1]
    gone = [k for k in b if k not in a]
    changed = [k for k in b if k in a and a[k] != b[k]]
    added = [k for k in a if k not in b]
    if gone or changed:
        return "lost", "removed %s changed %s" % (gone[:3], changed[:3])
    return "silent", "wrote into it: %s" % added[:4]


# ------------------------------------------------------------------ the runner

class Ctx:
    def __init__(self, args, base):
        self.args = args
        self.base = Path(base)
        self.fixtures = {}
        self.fixture_errors = {}
        self.xvfb = shutil.which("xvfb-run")

    def subst(self, s, case_dir):
        if not isinstance(s, str):
            return s
        s = s.replace("{fw}", self.args.firmware).replace("{repo}", str(corpus.REPO)).replace("{dir}", str(case_dir))
        for m in re.findall(r"\{fx:([\w-]+)\}", s):
            s = s.replace("{fx:%s}" % m, str(self.fixtures.get(m, self.base / "fixtures" / m)))
        return s

    def argv(self, argv, case_dir, case, n):
        a = [self.subst(x, case_dir) for x in argv]
        if a[0] == "mearm":
            return [self.args.mearm] + a[1:]
        if a[0] in ("mearm-view", "mearm-panel"):
            exe = self.args.mearm_view if a[0] == "mearm-view" else os.path.join(os.path.dirname(self.args.mearm),
                                                                                 "mearm-panel")
            if case.get("xvfb", True) and self.xvfb:
                # Leak checks off for the viewer, as tests/app/cli_test.cc has them: Mesa's llvmpipe keeps
                # allocations from its JIT-compiled code until exit, where LeakSanitizer cannot attribute them.
                return ["env", "ASAN_OPTIONS=detect_leaks=0", self.xvfb, "-a", "-n", str(n), exe] + a[1:]
            return ["env", "ASAN_OPTIONS=detect_leaks=0", exe] + a[1:]
        return a

    def env(self, case_dir):
        e = dict(os.environ)
        for k in ("DISPLAY", "WAYLAND_DISPLAY", "XAUTHORITY"):
            e.pop(k, None)
        e["HOME"] = str(case_dir)
        e["TMPDIR"] = str(case_dir)
        return e


class Case:
    def __init__(self, ctx, spec, index):
        self.ctx = ctx
        self.spec = spec
        self.index = index
        self.dir = None
        self.mounts = []
        self.fds = []
        self.results = []   # per step
        self.bg = {}

    # ---------------------------------------------------------- setup actions
    def path(self, p):
        return self.dir / self.ctx.subst(p, self.dir)

    def act(self, a):
        op = a[0]
        if op == "write":
            content = a[2]() if callable(a[2]) else a[2]
            p = self.path(a[1])
            p.parent.mkdir(parents=True, exist_ok=True)
            p.write_bytes(content.encode("utf-8", "surrogateescape") if isinstance(content, str) else content)
        elif op == "append":
            with open(self.path(a[1]), "ab") as f:
                f.write(a[2].encode() if isinstance(a[2], str) else a[2])
        elif op == "mkdir":
            self.path(a[1]).mkdir(parents=True, exist_ok=True)
        elif op == "rm":
            p = self.path(a[1])
            shutil.rmtree(p) if p.is_dir() else p.unlink()
        elif op == "copy":
            src = Path(self.ctx.subst(a[1], self.dir))
            dst = self.path(a[2])
            if not src.exists():
                raise SetupError("copy: %s does not exist" % src)
            dst.parent.mkdir(parents=True, exist_ok=True)
            if src.is_dir():
                shutil.copytree(src, dst, dirs_exist_ok=True)
            else:
                shutil.copyfile(src, dst)
        elif op == "truncate":
            p = self.path(a[1])
            n = a[2] if isinstance(a[2], int) else int(p.stat().st_size * a[2])
            os.truncate(p, n)
        elif op == "flip":
            p = self.path(a[1])
            data = bytearray(p.read_bytes())
            off = a[2] if isinstance(a[2], int) else int(len(data) * a[2])
            for i in range(off, min(len(data), off + a[3])):
                data[i] ^= a[4]
            p.write_bytes(bytes(data))
        elif op == "scramble_text":
            p = self.path(a[1])
            data = bytearray(p.read_bytes())
            if data[:4] != b"\x7fELF" or data[4] != 1:
                raise SetupError("scramble_text: not an ELF32")
            import struct
            import random
            shoff, = struct.unpack_from("<I", data, 32)
            shentsize, shnum, shstrndx = struct.unpack_from("<HHH", data, 46)
            strtab = struct.unpack_from("<IIIIII", data, shoff + shstrndx * shentsize)
            stroff = strtab[4]
            rnd = random.Random(3)
            done = False
            for i in range(shnum):
                name, typ, flags, addr, off, size = struct.unpack_from("<IIIIII", data, shoff + i * shentsize)
                nm = data[stroff + name: data.index(b"\0", stroff + name)]
                if nm == b".text":
                    for j in range(off + 0x80, off + size):  # keep the vector table: garbage after it
                        data[j] = rnd.randrange(256)
                    done = True
            if not done:
                raise SetupError("scramble_text: no .text")
            p.write_bytes(bytes(data))
        elif op == "tmpfs":
            opts = a[2] if len(a) > 2 else {}
            p = self.path(a[1])
            p.mkdir(parents=True, exist_ok=True)
            o = "size=" + opts.get("size", "64k") + (",ro" if opts.get("ro") else "")
            r = subprocess.run(["mount", "-t", "tmpfs", "-o", o, "tmpfs", str(p)], capture_output=True, text=True)
            if r.returncode:
                raise SetupError("mount tmpfs: " + r.stderr.strip())
            self.mounts.append(p)
            if opts.get("fill"):
                self.fill(p)
        elif op == "fill":
            self.fill(self.path(a[1]))
        elif op == "remount_ro":
            r = subprocess.run(["mount", "-o", "remount,ro", str(self.path(a[1]))], capture_output=True, text=True)
            if r.returncode:
                raise SetupError("remount ro: " + r.stderr.strip())
        elif op == "fifo":
            os.mkfifo(self.path(a[1]))
        elif op == "pty":
            master, slave = os.openpty()
            self.fds += [master, slave]
            os.symlink(os.ttyname(slave), self.path(a[1]))
        elif op == "symlink":
            os.symlink(self.ctx.subst(a[1], self.dir), self.path(a[2]))
        elif op == "tear":
            p = self.path(a[1])
            data = p.read_bytes().rstrip(b"\n")
            last = data.rfind(b"\n")
            p.write_bytes(data[: last + 1 + (len(data) - last - 1) // 2])
        elif op in ("csv_set", "csv_drop", "csv_add"):
            p = self.path(a[1])
            lines = p.read_text().split("\n")
            header = lines[0].split(",")
            if op == "csv_set":
                _, _, row, col, val = a
                ci = header.index(col)
                cells = lines[row].split(",")
                cells[ci] = val
                lines[row] = ",".join(cells)
            elif op == "csv_drop":
                ci = header.index(a[2])
                lines = [",".join(c for j, c in enumerate(l.split(",")) if j != ci) if l else l for l in lines]
            else:
                lines = [l + "," + (a[2] if i == 0 else a[3]) if l else l for i, l in enumerate(lines)]
            p.write_text("\n".join(lines))
        elif op == "mc_cut":
            _, d, keep, torn = a
            d = self.path(d)
            t = (d / "trials.csv").read_text().splitlines(True)
            r = (d / "routes.csv").read_text().splitlines(True)
            t_out = t[:1 + keep]
            r_out = [r[0]] + [l for l in r[1:] if int(l.split(",")[0]) < keep]
            nxt = [l for l in r[1:] if int(l.split(",")[0]) == keep]
            if torn == "routes" and nxt:
                r_out.append(nxt[0][: len(nxt[0]) // 2])
            if torn == "trials" and len(t) > 1 + keep:
                r_out += nxt
                t_out.append(t[1 + keep][: len(t[1 + keep]) // 2])
            (d / "trials.csv").write_text("".join(t_out))
            (d / "routes.csv").write_text("".join(r_out))
            for name in ["summary.json", "report.html"]:
                if (d / name).exists():
                    (d / name).unlink()
            if (d / "plots").exists():
                shutil.rmtree(d / "plots")
        else:
            raise SetupError("unknown action %r" % (op,))

    def fill(self, p):
        with open(p / "filler.bin", "wb", buffering=0) as f:
            for size in (65536, 4096, 512, 1):
                try:
                    while True:
                        f.write(b"\0" * size)
                except OSError:
                    pass

    def cleanup(self):
        for fd in self.fds:
            try:
                os.close(fd)
            except OSError:
                pass
        for m in reversed(self.mounts):
            subprocess.run(["umount", "-l", str(m)], capture_output=True)
        if self.dir and not self.ctx.args.keep:
            shutil.rmtree(self.dir, ignore_errors=True)

    # ---------------------------------------------------------- processes
    def start(self, st):
        argv = self.ctx.argv(st["argv"], self.dir, self.spec, 100 + self.index % 800)
        out_target = subprocess.PIPE
        out_file = None
        if st.get("stdout"):
            out_file = open(self.ctx.subst(st["stdout"], self.dir), "wb")
            out_target = out_file
        t0 = time.monotonic()
        p = subprocess.Popen(argv, cwd=self.dir, env=self.ctx.env(self.dir), stdin=subprocess.DEVNULL,
                             stdout=out_target, stderr=subprocess.PIPE, start_new_session=True)
        run = {"proc": p, "argv": argv, "t0": t0, "out": [], "err": [], "lock": threading.Lock(), "out_file": out_file}

        def reader(stream, key):
            for line in iter(stream.readline, b""):
                with run["lock"]:
                    run[key].append(line.decode("utf-8", "replace"))
            stream.close()

        threads = []
        if p.stdout:
            threads.append(threading.Thread(target=reader, args=(p.stdout, "out"), daemon=True))
        threads.append(threading.Thread(target=reader, args=(p.stderr, "err"), daemon=True))
        for t in threads:
            t.start()
        run["threads"] = threads
        return run

    def trigger_fired(self, run, trig):
        """(fired, how)."""
        with run["lock"]:
            out, err = list(run["out"]), list(run["err"])
        if "stdout_re" in trig:
            n = sum(1 for l in out if re.search(trig["stdout_re"], l))
            if n >= trig.get("count", 1):
                return True, "stdout"
        if "stderr_re" in trig:
            if any(re.search(trig["stderr_re"], l) for l in err):
                return True, "stderr"
        if "file" in trig and (self.dir / trig["file"]).exists():
            return True, "file"
        if "file_lines" in trig:
            f = self.dir / trig["file_lines"][0]
            try:
                if sum(1 for l in f.read_text().splitlines() if l.strip()) >= trig["file_lines"][1]:
                    return True, "file_lines"
            except OSError:
                pass
        if time.monotonic() - run["t0"] >= trig.get("or_after", 20):
            return True, "time"
        return False, ""

    def finish(self, run, timeout, signalled=False):
        """Waits for the process; kills its group at the timeout, or 2 s after a crash report."""
        p = run["proc"]
        timed_out = False
        crash_seen = None
        while p.poll() is None:
            now = time.monotonic()
            if now - run["t0"] >= timeout:
                timed_out = True
                break
            if crash_seen is None:
                with run["lock"]:
                    tail = "".join(run["err"][-20:])
                if any(m in tail for m in CRASH_MARKERS):
                    crash_seen = now
            elif now - crash_seen > 2.0:
                run["crash_killed"] = True
                break
            time.sleep(0.03)
        if p.poll() is None:
            killpg(p.pid)
            p.wait()
        for t in run["threads"]:
            t.join(timeout=0.5 if (signalled or timed_out or crash_seen) else 3)
        if run["out_file"]:
            run["out_file"].close()
        run["wall"] = time.monotonic() - run["t0"]
        run["rc"] = p.returncode
        run["timed_out"] = timed_out
        return run

    # ---------------------------------------------------------- judging
    def judge_output(self, st, run, killed_sig=None):
        """(class, reason) from the exit status and stderr alone."""
        rc = run["rc"]
        err = re.sub(r"\x1b\[[0-9;]*[A-Za-z]", "", "".join(run["err"]))
        lines = [l.strip() for l in err.split("\n") if l.strip() and not any(r.search(l) for r in PROGRESS)]
        first = lines[0][:160] if lines else ""
        for m in CRASH_MARKERS:
            if m in err:
                at = next((l for l in err.splitlines() if m in l), m)
                return "crash", "%s" % at.strip()[:160]
        if run["timed_out"]:
            return "hang", "no exit within %.0f s" % run["wall"]
        if rc < 0 and (killed_sig is None or -rc != killed_sig):
            return "crash", "killed by signal %d (%s)" % (-rc, signal.Signals(-rc).name)
        if rc >= 128 and not (killed_sig and rc == 128 + killed_sig):
            return "crash", "exit %d" % rc
        exp = st["expect"]
        if exp == "killed":
            return "clear", ""
        if rc == 0:
            if exp in ("ok", "error|ok", "error|fail|ok"):
                return "accepted", ""
            return "silent", "exit 0 on %s" % ("bad input" if exp.startswith("error") else "a run that cannot succeed")
        if exp == "ok":
            return "unclear", "expected success, got exit %d: %s" % (rc, first)
        codes = {"error": {2}, "fail": {1}, "error|fail": {1, 2}, "error|ok": {2}, "error|fail|ok": {1, 2}}[exp]
        if rc not in codes:
            return "unclear", "exit %d instead of %s: %s" % (rc, "/".join(map(str, sorted(codes))), first)
        if len(lines) != 1:
            return "unclear", "%d stderr lines: %s" % (len(lines), " | ".join(l[:80] for l in lines[:3]))
        line = lines[0]
        for r in RAW_TEXT:
            if re.search(r, line):
                return "unclear", "raw library text: " + line[:160]
        low = line.lower()
        tok = st.get("token")
        if tok:
            need = [tok] if isinstance(tok, str) else tok
            missing = [t for t in need if self.ctx.subst(t, self.dir).lower() not in low]
            if missing:
                return "unclear", "no %s in: %s" % (missing, line[:160])
        anyt = st.get("any")
        if anyt and not any(self.ctx.subst(t, self.dir).lower() in low for t in anyt):
            return "unclear", "none of %s in: %s" % (anyt, line[:160])
        return "clear", ""

    def check(self, c, run):
        """None or (class, reason) for one extra check."""
        op = c[0]
        if op == "json_stdout":
            try:
                json.loads("".join(run["out"]))
                return None
            except Exception:
                return "unclear", "stdout is not one JSON document"
        p = self.path(c[1]) if len(c) > 1 else None
        if op == "valid":
            if not p.exists():
                return "silent", "success claimed but %s missing" % c[1]
            ok, why = validate(p, c[2])
            return None if ok else ("lost", "%s: %s" % (c[1], why))
        if op == "absent":
            if p.exists() or p.is_symlink():
                if run["rc"] == 2:
                    return "silent", "%s was written before the input was refused" % c[1]
                return "silent", "%s was written, then exit %s" % (c[1], run["rc"])
            return None
        if op == "absent_or_valid":
            if not p.exists() or (p.is_dir() and all(q.name.endswith(".partial") for q in p.iterdir())):
                return None  # absent, empty, or only the journals a killed first run leaves
            ok, why = validate(p, c[2])
            return None if ok else ("lost", "%s left torn: %s" % (c[1], why))
        if op == "no_torn":
            if not p.exists():
                return None
            bad = validate_tree(p)
            return ("lost", "torn files: " + "; ".join(bad[:3])) if bad else None
        if op == "same":
            ref = Path(self.ctx.subst(c[2], self.dir))
            if not p.exists():
                return "lost", "%s missing" % c[1]
            if p.read_bytes() != ref.read_bytes():
                return "lost", "%s differs from an uninterrupted campaign's" % c[1]
            return None
        if op == "journal":
            for q in self.dir.rglob("*"):
                if q.is_file() and "partial" in q.name.lower() or (q.is_file() and "partial" in str(q.parent).lower()):
                    try:
                        rows = [l for l in q.read_text(errors="replace").splitlines() if re.match(r"^\d+,", l) and l.count(",") >= 10]
                    except OSError:
                        rows = []
                    if rows:
                        return None
            return "lost", "the killed trial's routes were not kept (no *.partial journal with rows)"
        raise SetupError("unknown check %r" % (op,))

    def run_step(self, st, timeout):
        """Runs one step; returns (class, reason, run)."""
        pre = {x: snapshot(self.path(x)) for x in st.get("preserve", [])}
        pre_kw = {x[0]: snapshot(self.path(x[0])) for x in st.get("keep_or_whole", [])}
        run = self.start(st)
        verdicts = []
        killed_sig = None
        kill = st.get("kill")
        if kill:
            p = run["proc"]
            while True:
                if p.poll() is not None:
                    break
                fired, how = self.trigger_fired(run, kill["when"])
                if fired:
                    break
                if time.monotonic() - run["t0"] > timeout:
                    break
                time.sleep(0.03)
            if p.poll() is not None:
                self.finish(run, timeout)
                cls, why = self.judge_output(dict(st, expect="error|ok"), run)
                verdicts.append(("unclear" if cls in ("clear", "accepted") else cls,
                                 "ended (exit %s) before the kill point%s" % (run["rc"], ": " + why if why else "")))
            else:
                time.sleep(kill["when"].get("delay", 0))
                tree = descendants(p.pid) if kill.get("orphans") else []
                killed_sig = SIGNALS[kill.get("sig", "KILL")]
                run["killed_at"] = round(time.monotonic() - run["t0"], 2)
                if kill.get("target", "group") == "group":
                    killpg(p.pid, killed_sig)
                else:
                    os.kill(p.pid, killed_sig)
                grace = kill.get("grace", 10) * self.ctx.args.scale
                self.finish(run, run["killed_at"] + grace, signalled=True)
                if run["timed_out"]:
                    verdicts.append(("hang", "still running %.0f s after SIG%s" % (grace, kill.get("sig"))))
                else:
                    verdicts.append(self.judge_output(st, run, killed_sig))
                if kill.get("orphans"):
                    deadline = time.monotonic() + kill.get("orphan_grace", 2.0) * self.ctx.args.scale
                    survivors = []
                    while time.monotonic() < deadline:
                        survivors = [pid for pid, stt in tree if alive(pid, stt)]
                        survivors += [q for q in procs_mentioning(str(self.dir)) if q not in survivors]
                        if not survivors:
                            break
                        time.sleep(0.1)
                    if survivors:
                        verdicts.append(("silent", "%d worker process(es) still alive %.1f s after the parent died"
                                         % (len(survivors), kill.get("orphan_grace", 2.0) * self.ctx.args.scale)))
                        for q in survivors:
                            try:
                                os.kill(q, signal.SIGKILL)
                            except OSError:
                                pass
                killpg(p.pid)
        elif st.get("bg"):
            self.bg[st["bg"]] = (st, run, pre, pre_kw)
            trig = st.get("ready") or {"or_after": 1}
            while run["proc"].poll() is None and not self.trigger_fired(run, trig)[0]:
                time.sleep(0.03)
            time.sleep(trig.get("delay", 0))
            return None
        else:
            self.finish(run, timeout)
            if run.get("rc") == 5 and XVFB_CLEANUP_ERROR in "".join(run["err"]):
                # xvfb-run's own exit: it could not remove its temporary folder
                # (its X server still writing there, seen under load), whatever
                # the command did. Not the command's verdict: run it once more.
                killpg(run["proc"].pid)
                run = self.start(st)
                self.finish(run, timeout)
            verdicts.append(self.judge_output(st, run))
            if not run["timed_out"] and not run.get("crash_killed"):
                leaked = group_members(run["proc"].pid)
                t_end = time.monotonic() + 1.0
                while leaked and time.monotonic() < t_end:
                    time.sleep(0.1)
                    leaked = group_members(run["proc"].pid)
                if leaked:
                    verdicts.append(("silent", "%d process(es) still running after it exited" % len(leaked)))
            killpg(run["proc"].pid)
        return self.after(st, run, pre, pre_kw, verdicts)

    def after(self, st, run, pre, pre_kw, verdicts):
        for x, before in pre.items():
            d = compare(before, snapshot(self.path(x)))
            if d:
                verdicts.append((d[0], "%s %s" % (x, d[1])))
        for x, kind in st.get("keep_or_whole", []):
            if results_only(snapshot(self.path(x))) != results_only(pre_kw[x]):
                ok, why = validate(self.path(x), kind)
                if not ok:
                    verdicts.append(("lost", "%s neither kept nor whole: %s" % (x, why)))
                elif run.get("rc") not in (0, None) and st["expect"] != "killed":
                    verdicts.append(("lost", "%s replaced though the command failed (exit %s)" % (x, run["rc"])))
        for c in st.get("checks", []):
            if c[0] == "valid" and run["rc"] != 0 and st["expect"] != "killed":
                continue  # a refusal needs no output
            if c[0] == "json_stdout" and run["rc"] != 0:
                continue
            r = self.check(c, run)
            if r:
                verdicts.append(r)
        cls, why = max(verdicts, key=lambda v: RANK[v[0]])
        if RANK[cls] == 0:
            cls = verdicts[0][0]
        self.results.append({"argv": [os.path.basename(run["argv"][0])] + run["argv"][1:], "rc": run.get("rc"),
                             "wall_s": round(run.get("wall", 0), 2), "class": cls, "reason": why,
                             "killed_at": run.get("killed_at"),
                             "stderr": "".join(run["err"])[-1500:]})
        return cls, why, run

    def run(self):
        spec = self.spec
        timeout = (spec.get("timeout") or self.ctx.args.timeout) * self.ctx.args.scale
        for fx in fixtures_of(spec):
            if fx in self.ctx.fixture_errors:
                cls, why = self.ctx.fixture_errors[fx]
                return {"class": cls, "reason": "fixture %s: %s" % (fx, why)}
        self.dir = Path(tempfile.mkdtemp(prefix="c%03d_" % self.index, dir=self.ctx.base / "cases"))
        try:
            for a in spec["setup"]:
                self.act(a)
            worst = None
            for st in spec["steps"]:
                if "do" in st:
                    self.act(st["do"])
                    continue
                if "join" in st:
                    bst, run, pre, pre_kw = self.bg.pop(st["join"])
                    merged = dict(bst, **{k: v for k, v in st.items() if k != "join"})
                    self.finish(run, timeout)
                    v = [self.judge_output(merged, run)]
                    killpg(run["proc"].pid)
                    r = self.after(merged, run, pre, pre_kw, v)
                else:
                    r = self.run_step(st, timeout)
                if r is None:
                    continue
                cls, why, _ = r
                if worst is None or RANK[cls] > RANK[worst[0]]:
                    worst = (cls, why)
            for name, (bst, run, pre, pre_kw) in list(self.bg.items()):
                killpg(run["proc"].pid)
            if RANK[worst[0]] == 0:
                any_error = any(s.get("expect", "ok") not in ("ok", "killed") for s in spec["steps"] if "do" not in s)
                worst = ("clear" if any_error or any(s.get("expect") == "killed" for s in spec["steps"]) else "accepted", "")
                if all(r["class"] == "accepted" for r in self.results) and len(self.results) == 1:
                    worst = ("accepted", "")
            return {"class": worst[0], "reason": worst[1]}
        except SetupError as e:
            return {"class": "unclear", "reason": "SETUP ERROR: %s" % e, "setup_error": True}
        finally:
            self.cleanup()


def fixtures_of(spec):
    text = json.dumps([spec["setup"], spec["steps"]], default=lambda o: "<callable>")
    return sorted(set(re.findall(r"\{fx:([\w-]+)\}", text)))


def build_fixture(ctx, name):
    d = ctx.base / "fixtures" / name
    d.mkdir(parents=True)
    for st in corpus.FIXTURES[name]:
        if isinstance(st, tuple):
            (d / st[1]).write_text(st[2])
            continue
        argv = ctx.argv(st, d, {}, 900)
        t0 = time.monotonic()
        try:
            r = subprocess.run(argv, cwd=d, env=ctx.env(d), stdin=subprocess.DEVNULL, capture_output=True,
                               timeout=ctx.args.timeout * 3, start_new_session=True)
        except subprocess.TimeoutExpired:
            ctx.fixture_errors[name] = ("hang", "%s timed out" % " ".join(st))
            return
        err = r.stderr.decode("utf-8", "replace")
        if r.returncode != 0 or any(m in err for m in CRASH_MARKERS):
            crash = r.returncode < 0 or r.returncode >= 128 or any(m in err for m in CRASH_MARKERS)
            ctx.fixture_errors[name] = ("crash" if crash else "unclear",
                                        "`%s` exit %d: %s" % (" ".join(st[:3]), r.returncode, err.strip()[-200:]))
            return
        ctx.fixture_times = getattr(ctx, "fixture_times", {})
        ctx.fixture_times[name] = time.monotonic() - t0
    ctx.fixtures[name] = d


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mearm", required=True)
    ap.add_argument("--mearm-view", required=True)
    ap.add_argument("--firmware", required=True)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=60.0, help="per-step wall limit, s (default 60)")
    ap.add_argument("--scale", type=float, default=1.0,
                    help="multiply every time limit (the cases' own short ones too) by this, e.g. 3 for an ASan build")
    ap.add_argument("--only", help="run the cases whose id matches this regex")
    ap.add_argument("--fast", action="store_true", help="skip the slow cases (killed campaigns ...)")
    ap.add_argument("--json", help="write per-case results here")
    ap.add_argument("--keep", action="store_true", help="keep the temp dirs")
    ap.add_argument("--list", action="store_true", help="list the cases and exit")
    ap.add_argument("--every", type=int, default=1, help="run every Nth case only (a fixed sample, for CI)")
    ap.add_argument("--known", help="a file of case ids still open (one a line, # comments): they are reported, "
                                    "not failed; one that now holds fails until it is taken off the list")
    args = ap.parse_args()
    for k in ("mearm", "mearm_view", "firmware"):
        setattr(args, k, os.path.abspath(getattr(args, k)))

    cases = [c for c in corpus.CASES if (not args.only or re.search(args.only, c["id"])) and not (args.fast and c["slow"])]
    cases = cases[::max(1, args.every)]
    known = set()
    if args.known:
        with open(args.known) as f:
            known = {l.split("#")[0].strip() for l in f} - {""}
    if args.list:
        for c in cases:
            print("%-45s %-16s %s" % (c["id"], c["kind"], "slow" if c["slow"] else ""))
        print("%d cases" % len(cases))
        return 0
    for p in (args.mearm, args.firmware):
        if not os.path.exists(p):
            print("run_corpus: %s does not exist" % p, file=sys.stderr)
            return 2

    base = Path(tempfile.mkdtemp(prefix="mearm_adv_"))
    (base / "cases").mkdir()
    ctx = Ctx(args, base)
    t0 = time.monotonic()
    needed = sorted({f for c in cases for f in fixtures_of(c)})
    with concurrent.futures.ThreadPoolExecutor(max(1, args.jobs)) as ex:
        list(ex.map(lambda n: build_fixture(ctx, n), needed))
    print("fixtures: %s in %.1f s%s" % (", ".join(needed), time.monotonic() - t0,
                                         "".join("\n  FIXTURE %s: %s %s" % (k, v[0], v[1]) for k, v in ctx.fixture_errors.items())),
          flush=True)

    order = sorted(range(len(cases)), key=lambda i: (not cases[i]["slow"], -(cases[i].get("timeout") or 0), i))
    results = [None] * len(cases)

    def work(i):
        c = cases[i]
        t = time.monotonic()
        case = Case(ctx, c, corpus.CASES.index(c))
        try:
            r = case.run()
        except Exception:
            r = {"class": "unclear", "reason": "RUNNER ERROR: " + traceback.format_exc(limit=3).replace("\n", " | ")[-300:],
                 "setup_error": True}
        r.update(id=c["id"], kind=c["kind"], slow=c["slow"], wall_s=round(time.monotonic() - t, 2), steps=case.results,
                 note=c.get("note", ""))
        results[i] = r
        return r

    with concurrent.futures.ThreadPoolExecutor(max(1, args.jobs)) as ex:
        for n, r in enumerate(ex.map(work, order), 1):
            if r["class"] not in ("clear", "accepted") and os.isatty(1):
                print("  [%d/%d] %-40s %s" % (n, len(cases), r["id"], r["class"]), flush=True)
    total = time.monotonic() - t0
    shutil.rmtree(base, ignore_errors=True) if not args.keep else None

    tally = {k: 0 for k in CLASSES}
    by_kind = {}
    for r in results:
        tally[r["class"]] += 1
        by_kind.setdefault(r["kind"], {k: 0 for k in CLASSES})[r["class"]] += 1
    print("\n%d cases in %.0f s (--jobs %d%s) against %s" % (len(results), total, args.jobs, ", --fast" if args.fast else "",
                                                         args.mearm))
    print("by class: " + "  ".join("%s %d" % (k, v) for k, v in tally.items()))
    print("\nby kind:%s" % "".join(" %8s" % k for k in CLASSES))
    for kind in sorted(by_kind):
        print("  %-16s" % kind + "".join(" %8s" % (by_kind[kind][k] or ".") for k in CLASSES))
    bad = [r for r in results if r["class"] not in ("clear", "accepted")]
    if bad:
        print("\nnot clear/accepted (%d):" % len(bad))
        for r in sorted(bad, key=lambda r: (CLASSES.index(r["class"]), r["id"])):
            print("  %-8s %-42s %s" % (r["class"], r["id"], r["reason"][:200]))
    setup_errors = [r for r in results if r.get("setup_error")]
    if setup_errors:
        print("\n%d cases could not be set up (runner/corpus problem): %s" % (len(setup_errors),
                                                                             ", ".join(r["id"] for r in setup_errors)))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"binary": args.mearm, "wall_s": round(total, 1), "tally": tally, "by_kind": by_kind,
                       "cases": results}, f, indent=1)
    if not args.known:
        return 0 if not bad else 1
    regressions = [r["id"] for r in bad if r["id"] not in known]
    now_hold = sorted(r["id"] for r in results if r["id"] in known and r["class"] in ("clear", "accepted"))
    print("\nknown open cases: %d of the %d not clear/accepted" % (len(bad) - len(regressions), len(bad)))
    if regressions:
        print("NOT KNOWN (a regression, or a new case that fails): " + ", ".join(regressions))
    if now_hold:
        print("now hold, take them off %s: %s" % (args.known, ", ".join(now_hold)))
    return 0 if not regressions and not now_hold else 1


if __name__ == "__main__":
    sys.exit(main())
