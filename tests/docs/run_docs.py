#!/usr/bin/python3
"""The docs test (CTest `docs_examples`): every documented example runs as written.

It extracts every fenced ```sh, ```bash and ```python block of README.md, docs/*.md,
models/README.md, results/README.md and results/*/README.md, and runs each one; every block
must exit 0.

  - A clean copy per Markdown file: the repository's files (`git ls-files`, with untracked files
    that git does not ignore) copied to a scratch directory, where that file's blocks run in
    order from the copy's root, so that a block may use what an earlier block of the same file
    wrote. `build` in the copy is a link to the build under test (build/apps/huauv,
    build/python), and the build is installed with `cmake --install` into a scratch prefix whose
    bin/ comes first on PATH, so `huauv` is the tested binary, as after scripts/quickstart.sh;
    first, a new shell with only that bin/ and /usr/bin:/bin on its PATH must run
    `huauv train config.yaml` (the project card's command).
  - sh and bash blocks run with `bash -e -o pipefail`, python blocks with /usr/bin/python3 and
    PYTHONPATH=build/python (docs/python.md's set-up); MPLBACKEND=Agg.
  - HUAUV_DOCS_EPISODES=N (default 3) is in the environment: `huauv train` then trains at most
    N episodes, whatever the block asks (apps/huauv; docs/usage.md, "The docs test").
  - A block that must not run here is marked, on the last non-blank line before its fence, with
        <!-- docs-test: skip (the reason) -->
    The reason is required (hours of training, a SLURM cluster, a package Debian lacks, ...);
    an unmarked block is run, and a marker without a reason fails the test.

  run_docs.py SOURCE_DIR BUILD_DIR WORK_DIR [--only FILE.md ...] [--list] [--timeout S]
"""
import argparse
import glob
import os
import re
import shutil
import signal
import subprocess
import sys
import time

FENCE = re.compile(r"^(\s*)(`{3,}|~{3,})\s*([A-Za-z0-9_+-]*)\s*$")
MARKER = re.compile(r"^\s*<!--\s*docs-test:(.*?)-->\s*$")
SKIP = re.compile(r"^\s*skip\s*\((.+)\)\s*$")
LANGS = {"sh": "sh", "bash": "sh", "shell": "sh", "python": "python", "py": "python"}


def doc_files(src):
    files = ["README.md", *sorted(glob.glob("docs/*.md", root_dir=src)), "models/README.md", "results/README.md",
             *sorted(glob.glob("results/*/README.md", root_dir=src))]
    return [f for f in files if os.path.exists(os.path.join(src, f))]


def blocks(path, rel):
    """(line, lang, code, skip_reason or None, error or None) of each sh/bash/python block."""
    out = []
    lines = open(path, encoding="utf-8").read().split("\n")
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        indent, fence, lang = m.groups()
        start = i
        body = []
        i += 1
        while i < len(lines):
            e = FENCE.match(lines[i])
            if e and e.group(2)[0] == fence[0] and len(e.group(2)) >= len(fence) and not e.group(3):
                break
            body.append(lines[i][len(indent):] if lines[i].startswith(indent) else lines[i].lstrip())
            i += 1
        i += 1
        kind = LANGS.get(lang.lower())
        if kind is None:
            continue
        j = start - 1
        while j >= 0 and not lines[j].strip():
            j -= 1
        skip = err = None
        mk = MARKER.match(lines[j]) if j >= 0 else None
        if mk:
            s = SKIP.match(mk.group(1))
            if s and s.group(1).strip():
                skip = s.group(1).strip()
            else:
                err = f"{rel}:{j + 1}: bad docs-test marker {lines[j].strip()!r}: write <!-- docs-test: skip (reason) -->"
        out.append((start + 1, kind, "\n".join(body) + "\n", skip, err))
    return out


def clean_copy(src, build, dst):
    files = subprocess.run(["git", "-C", src, "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                           check=True, capture_output=True).stdout.decode().split("\0")
    for f in files:
        if not f or not os.path.isfile(os.path.join(src, f)) or f == "build" or f.startswith("build/"):
            continue
        os.makedirs(os.path.join(dst, os.path.dirname(f)), exist_ok=True)
        shutil.copy2(os.path.join(src, f), os.path.join(dst, f), follow_symlinks=False)
    os.symlink(os.path.abspath(build), os.path.join(dst, "build"))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("src")
    ap.add_argument("build")
    ap.add_argument("work")
    ap.add_argument("--only", nargs="+", help="these Markdown files only (paths relative to SOURCE_DIR)")
    ap.add_argument("--list", action="store_true", help="list the blocks and their markers, run nothing")
    ap.add_argument("--timeout", type=float, default=240, help="seconds per block (default 240)")
    a = ap.parse_args()
    src, build, work = (os.path.abspath(p) for p in (a.src, a.build, a.work))
    docs = a.only or doc_files(src)

    found = [(d, *b) for d in docs for b in blocks(os.path.join(src, d), d)]
    errors = [b[5] for b in found if b[5]]
    if a.list:
        for d, line, kind, code, skip, err in found:
            print(f"{d}:{line} {kind} {'skip: ' + skip if skip else 'run'}{'  ' + err if err else ''}")
        return 1 if errors else 0

    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    prefix = os.path.join(work, "prefix")
    r = subprocess.run(["cmake", "--install", build, "--prefix", prefix], capture_output=True, text=True)
    if r.returncode != 0 or not os.access(os.path.join(prefix, "bin", "huauv"), os.X_OK):
        print(f"docs test: cmake --install {build} --prefix {prefix} failed:\n{r.stdout}{r.stderr}")
        return 1
    # What the project's card promises after the install: a new shell (a login PATH with the
    # prefix's bin/, nothing else of this environment) runs `huauv train config.yaml`.
    card = os.path.join(work, "card")
    os.makedirs(card)
    open(os.path.join(card, "config.yaml"), "w").write("scenario: env1\nmethod: ddpg\n")
    r = subprocess.run(["env", "-i", f"HOME={card}", f"PATH={os.path.join(prefix, 'bin')}:/usr/bin:/bin",
                        "HUAUV_DOCS_EPISODES=2", "bash", "-c", "huauv train config.yaml"],
                       cwd=card, capture_output=True, text=True)
    if r.returncode != 0 or not os.path.exists(os.path.join(card, "run", "checkpoint.bin")):
        print(f"docs test: `huauv train config.yaml` in a new shell failed (rc {r.returncode}):\n{r.stdout}{r.stderr}")
        return 1
    print("  ok   installed: a new shell runs `huauv train config.yaml`", flush=True)
    env = dict(os.environ)
    env["PATH"] = os.path.join(prefix, "bin") + os.pathsep + env.get("PATH", "")
    env.setdefault("HUAUV_DOCS_EPISODES", "3")
    env["MPLBACKEND"] = "Agg"
    env.pop("HUAUV_BIN", None)  # the scripts' own default (build/apps/huauv), as a reader has it

    failed, ran, skipped = [], 0, 0
    t_all = time.monotonic()
    for d in docs:
        mine = [b for b in found if b[0] == d]
        copy = os.path.join(work, re.sub(r"[^A-Za-z0-9]+", "_", d))
        # A copy of the tree (some 45 MB) only where a block runs, removed once they all pass: a
        # copy per file ran a CI machine out of disk.
        if any(not b[4] and not b[5] for b in mine):
            clean_copy(src, build, copy)
        failed_before = len(failed)
        for _, line, kind, code, skip, err in mine:
            where = f"{d}:{line}"
            if err:
                continue
            if skip:
                skipped += 1
                print(f"  skip {where} ({skip})", flush=True)
                continue
            script = os.path.join(work, f"block_{len(os.listdir(work))}.{'py' if kind == 'python' else 'sh'}")
            open(script, "w").write(code)
            cmd = ["/usr/bin/python3", script] if kind == "python" else ["bash", "-e", "-o", "pipefail", script]
            benv = dict(env)
            if kind == "python":
                benv["PYTHONPATH"] = os.path.join(copy, "build", "python")
            t0 = time.monotonic()
            # Its own process group, so that a timeout ends everything the block started.
            p = subprocess.Popen(cmd, cwd=copy, env=benv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                 stdin=subprocess.DEVNULL, text=True, start_new_session=True)
            try:
                log = p.communicate(timeout=a.timeout)[0]
                rc = p.returncode
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                log = p.communicate()[0] + f"\n(killed after {a.timeout:.0f} s)"
                rc = "timeout"
            finally:
                try:
                    os.killpg(p.pid, signal.SIGKILL)  # whatever the block left running
                except ProcessLookupError:
                    pass
            dt = time.monotonic() - t0
            ran += 1
            print(f"  {'ok  ' if rc == 0 else 'FAIL'} {where} {kind} {dt:6.1f} s", flush=True)
            if rc != 0:
                failed.append((where, rc, code, log))
        if len(failed) == failed_before:
            shutil.rmtree(copy, ignore_errors=True)
    for where, rc, code, log in failed:
        print(f"\n--- {where}: exit {rc}\n{code}--- output (last 3000 characters):\n{log[-3000:]}")
    for e in errors:
        print(e)
    print(f"\ndocs test: {ran} blocks run, {len(failed)} failed, {skipped} marked skip, {len(errors)} bad markers, "
          f"{len(docs)} files, {time.monotonic() - t_all:.0f} s")
    return 1 if failed or errors else 0


if __name__ == "__main__":
    sys.exit(main())
