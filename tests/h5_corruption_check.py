#!/usr/bin/python3
"""CTest h5_corruption: huauv's own HDF5 files damaged at seeded random places, and every reader
of them run on each damaged copy.

The files: an eval file (3 trials with trajectories), a grid file and a training log, made by
BINARY. Each is damaged CASES times: a byte flipped (XOR with a random non-zero byte) in its
metadata (superblock, object headers, chunk indexes, heaps), in an attribute's stored value
(the strings' bytes, found by searching the file for them), or in a chunk of a dataset
(located through h5py's chunk info), or the file cut short, a quarter each.

The readers: `huauv report` (eval and train files), `huauv view --no-replay` (all three),
h5py reading every dataset and attribute, and the scripts' own readers: the grid reader of
plot_success_map.py, the train reader of training_segments.py, and the reuse checks that decide
a complete file need not be made again (agent_maps.py for grids, eval_kept_checkpoints.py for
eval files). Each outcome is one of
  ok        exit 0 (or no exception) and the same output as for the undamaged file
  detected  exit 2 naming the file; report's provenance naming a train.h5 unreadable; an
            exception from h5py; a script's own refusal (REFUSALS); a reuse check saying no
  wrong     exit 0 with other output; a reuse check saying yes to a damaged file
  crash     killed by a signal
  other     another exit status, exit 2 without the file's name, a hang (20 s), an exception
            a script or a reuse check lets out
and the test passes when no case is wrong, crash or other. --no-assert only counts (to measure
the files of an older binary).

Usage: h5_corruption_check.py BINARY WORKDIR [--cases N] [--seed S] [--no-assert] [--no-view]
"""
import argparse
import glob
import hashlib
import io
import os
import pickle
import random
import shutil
import signal
import subprocess
import sys
from contextlib import redirect_stderr, redirect_stdout

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CFG = os.path.join(ROOT, "configs", "experiments", "table2")
OUTCOMES = ("ok", "detected", "wrong", "crash", "other")
CLASSES = ("meta", "attr", "data", "truncate")
# How a script's reader refuses a file: plot_success_map.py's InputError names it (main exits 2),
# training_segments.py prints its name and exits 2.
REFUSALS = {"plot_success_map": "InputError: ", "training_segments": "SystemExit(2)"}


def script_module(name):
    """Imports scripts/**/NAME.py (the scripts folder may have subfolders)."""
    hits = glob.glob(os.path.join(ROOT, "scripts", "**", name + ".py"), recursive=True)
    if not hits:
        sys.exit(f"h5_corruption: scripts/**/{name}.py not found")
    sys.path.insert(0, os.path.dirname(hits[0]))
    return __import__(name)


def run(cmd, **kw):
    r = subprocess.run([str(c) for c in cmd], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)
    if r.returncode != 0:
        sys.exit(f"h5_corruption: {' '.join(map(str, cmd))} exited {r.returncode}:\n{r.stdout[-2000:]}")


def make_files(binary, w):
    """The three pristine files, each in the layout its readers expect."""
    ev = os.path.join(w, "src", "run", "eval", "lee_s0.h5")
    run([binary, "eval", "default", "--trials", 3, "--seed", 0, "--out", ev])
    grid = os.path.join(w, "src", "grid.h5")
    run([binary, "eval", os.path.join(CFG, "lee_env2_air_water.yaml"), "--seed", 1000, "--grid",
         "{spacing: 2.0, trials: 1}", "--out", grid])
    tr = os.path.join(w, "src", "run", "train", "ddpg_env1_s0")
    run([binary, "train", os.path.join(CFG, "ddpg_env1.yaml"), "--episodes", 3, "--seed", 0, "--out", tr])
    return {"eval": ev, "grid": grid, "train": os.path.join(tr, "train.h5")}


# --- where the bytes are ------------------------------------------------------------------------

def regions(path):
    """Byte ranges of dataset chunks and of attribute strings (16 bytes and longer)."""
    data, strings = [], set()
    with h5py.File(path, "r") as f:
        def visit(_, o):
            for v in o.attrs.values():
                if isinstance(v, (bytes, str)) and len(v) >= 16:
                    strings.add(v.encode() if isinstance(v, str) else bytes(v))
            if isinstance(o, h5py.Dataset) and o.chunks:
                for i in range(o.id.get_num_chunks()):
                    c = o.id.get_chunk_info(i)
                    data.append((c.byte_offset, c.byte_offset + c.size))
        visit("/", f)
        f.visititems(visit)
    raw = open(path, "rb").read()
    attr = []
    for s in strings:
        at = raw.find(s)
        while at >= 0:
            attr.append((at, at + len(s)))
            at = raw.find(s, at + 1)
    return len(raw), data, attr


def positions(size, data, attr):
    inside = lambda p, rs: any(a <= p < b for a, b in rs)
    meta = [p for p in range(size) if not inside(p, data) and not inside(p, attr)]
    return {"meta": meta, "attr": [p for a, b in attr for p in range(a, b)], "data": [p for a, b in data for p in range(a, b)]}


def damage(src, dst, cls, pos, rnd):
    raw = bytearray(open(src, "rb").read())
    if cls == "truncate":
        n = rnd.randrange(len(raw))
        what = f"cut to {n} of {len(raw)} bytes"
        raw = raw[:n]
    else:
        p = rnd.choice(pos[cls])
        x = rnd.randrange(1, 256)
        raw[p] ^= x
        what = f"byte {p} ^= 0x{x:02x} ({cls})"
    with open(dst, "wb") as f:
        f.write(raw)
    return what


# --- readers ------------------------------------------------------------------------------------

def digest(obj):
    return hashlib.sha256(pickle.dumps(obj, protocol=4)).hexdigest()


def h5py_all(path):
    out = []
    with h5py.File(path, "r") as f:
        def visit(name, o):
            out.append((name, sorted((k, np.asarray(v).tobytes(), str(np.asarray(v).dtype)) for k, v in o.attrs.items())))
            if isinstance(o, h5py.Dataset):
                d = o[()]
                out.append((name, d.dtype.str, d.shape, np.ascontiguousarray(d).tobytes()))
        visit("/", f)
        f.visititems(visit)
    return out


def in_child(fn, path):
    """fn(path) in a forked child: ('value', digest) or ('raised', text) or ('signal', n)."""
    rd, wr = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(rd)
        try:
            with redirect_stdout(io.StringIO()), redirect_stderr(io.StringIO()):
                res = ("value", digest(fn(path)))
        except SystemExit as e:
            res = ("raised", f"SystemExit({e.code})")
        except BaseException as e:  # noqa: BLE001 - any exception is a refusal
            res = ("raised", f"{type(e).__name__}: {e}")
        os.write(wr, pickle.dumps(res))
        os._exit(0)
    os.close(wr)
    chunks = []
    while True:
        b = os.read(rd, 65536)
        if not b:
            break
        chunks.append(b)
    os.close(rd)
    _, status = os.waitpid(pid, 0)
    if os.WIFSIGNALED(status):
        return ("signal", os.WTERMSIG(status))
    return pickle.loads(b"".join(chunks)) if chunks else ("signal", -1)


class Readers:
    def __init__(self, binary, w, view):
        self.binary, self.w, self.view = binary, w, view
        psm = script_module("plot_success_map")
        am = script_module("agent_maps")
        ts = script_module("training_segments")
        ek = script_module("eval_kept_checkpoints")
        self.py = {
            "grid": {"plot_success_map": psm.read_grid, "agent_maps reuse": am.complete},
            "train": {"training_segments": lambda p: ts.load(p)[1:]},
            "eval": {"eval_kept reuse": lambda p: ek.complete(p, 3)},
        }

    def cli(self, kind, path):
        """{reader: (rc, output)} of the command-line readers of a file at `path`."""
        out = {}
        if kind in ("eval", "train"):
            rep = os.path.join(self.w, "rep")
            shutil.rmtree(rep, ignore_errors=True)
            os.makedirs(rep)
            run_dir = os.path.dirname(os.path.dirname(path)) if kind == "eval" else \
                os.path.dirname(os.path.dirname(os.path.dirname(path)))
            out["report"] = self.call(["report", run_dir, "--out", rep], rep)
        if self.view:
            html = os.path.join(self.w, "view.html")
            if os.path.exists(html):
                os.remove(html)
            out["view"] = self.call(["view", path, "--no-replay", "--out", html], html)
        return out

    def call(self, args, result):
        try:
            r = subprocess.run([self.binary, *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=20)
        except subprocess.TimeoutExpired:
            return ("hang", "")
        text = r.stdout.decode(errors="replace")
        files = sorted(glob.glob(os.path.join(result, "*"))) if os.path.isdir(result) else [result]
        body = b""
        for f in files:
            if os.path.isfile(f):
                body += open(f, "rb").read()
        return (r.returncode, text, body.decode(errors="replace"))

    def python(self, kind, path):
        out = {"h5py": in_child(h5py_all, path)}
        for name, fn in self.py[kind].items():
            out[name] = in_child(fn, path)
        return out


def judge(reader, got, ref, path, intact):
    """One outcome; intact: h5py read every dataset and attribute as in the pristine file."""
    if reader in ("report", "view"):
        rc, text, body = got
        if rc == "hang":
            return "other"
        if rc < 0 or rc >= 128:
            return "crash"
        if rc == 0 and body == ref[2]:
            return "ok"
        if rc == 0:
            # report's provenance lists a train.h5 it cannot read as unreadable, and goes on.
            row = f"| {os.path.basename(os.path.dirname(path))} | unreadable: "
            return "detected" if reader == "report" and row in body and not intact else "wrong"
        return "detected" if rc == 2 and path in text else "other"
    if got[0] == "signal":
        return "crash"
    if reader.endswith("reuse"):
        if got == ref:  # yes, as for the pristine file: right only if the file is intact
            return "ok" if intact else "wrong"
        return "detected" if got[0] == "value" else "other"  # no, or an exception it let out
    if got[0] == "raised":  # h5py may raise anything; a script refuses in its own way only
        return "detected" if reader == "h5py" or got[1].startswith(REFUSALS[reader]) else "other"
    return "ok" if got == ref else "wrong"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("workdir")
    ap.add_argument("--cases", type=int, default=80, help="damaged copies per file (default 80)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--no-assert", action="store_true")
    ap.add_argument("--no-view", action="store_true")
    a = ap.parse_args()
    binary, w = os.path.abspath(a.binary), os.path.abspath(a.workdir)
    shutil.rmtree(w, ignore_errors=True)
    os.makedirs(w)
    files = make_files(binary, w)
    readers = Readers(binary, w, not a.no_view)
    rnd = random.Random(a.seed)
    counts, bad = {}, []
    for kind, src in files.items():
        size, data, attr = regions(src)
        pos = positions(size, data, attr)
        ref = {**readers.cli(kind, src), **readers.python(kind, src)}
        if readers.view and ref["view"][0] != 0 and "built without the viewer page" in ref["view"][1]:
            print("h5_corruption: view not checked: this binary was built without the viewer page (npm ci in viewer/)")
            readers.view = False
            del ref["view"]
        for r, v in ref.items():
            if (r in ("report", "view") and v[0] != 0) or (r not in ("report", "view") and v[0] != "value"):
                sys.exit(f"h5_corruption: {r} fails on the undamaged {kind} file: {v}")
        # The damaged copy sits where the pristine file was, so that the readers find it as usual.
        keep = src + ".pristine"
        shutil.copyfile(src, keep)
        for i in range(a.cases):
            cls = CLASSES[i % 4]
            what = damage(keep, src, cls, pos, rnd)
            got = {**readers.python(kind, src), **readers.cli(kind, src)}
            intact = got["h5py"] == ref["h5py"]
            for r, g in got.items():
                o = judge(r, g, ref[r], src, intact)
                counts.setdefault((kind, cls, r), dict.fromkeys(OUTCOMES, 0))[o] += 1
                if o in ("wrong", "crash", "other"):
                    bad.append(f"{kind} {what}: {r} {o}: " + " ".join(str(g[1]).split())[-240:])
        shutil.copyfile(keep, src)
    print(f"{'file':6} {'damage':9} {'reader':18} " + " ".join(f"{o:>8}" for o in OUTCOMES))
    total = dict.fromkeys(OUTCOMES, 0)
    for (kind, cls, r), c in sorted(counts.items()):
        print(f"{kind:6} {cls:9} {r:18} " + " ".join(f"{c[o]:8d}" for o in OUTCOMES))
        for o in OUTCOMES:
            total[o] += c[o]
    print(f"{'all':35} " + " ".join(f"{total[o]:8d}" for o in OUTCOMES))
    print(f"h5_corruption: {a.cases * len(files)} damaged files, {sum(total.values())} reads")
    for b in bad[:40]:
        print("  " + b)
    if bad and not a.no_assert:
        sys.exit(f"h5_corruption: {len(bad)} reads were wrong, crashed or failed otherwise")


if __name__ == "__main__":
    main()
