#!/usr/bin/python3
"""Adopts finished training run directories into a sweep's OUT, so the workflow does not train
them again (docs/cluster.md "Reuse").

  adopt_runs.py --sweep SPEC --into OUT [--link] [--seeds K|A-B] SRC_RUN_DIR...

A source is adopted as OUT/train/<run>/ when `huauv config show --stored SRC/config.yaml` equals the
resolved config of that run of the sweep, seed included (train.keep_checkpoints_every, an output
option, aside), and its training finished (train.h5 complete, checkpoint.bin present). Its files
are copied, the checkpoints (*.bin) symlinked instead with --link (they are replaced by rename,
never written in place, so the source stays untouched), and done.json records the source. A run
already finished or started in OUT is kept, and a source that matches no run is skipped, each
with a message. The source is only read. Exit 2 for a bad spec or a changed config in OUT.
The same happens for the directories a spec lists under reuse:.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sweep  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("src", nargs="+", help="finished run directories (huauv train --out)")
    ap.add_argument("--sweep", required=True, help="sweep spec, e.g. configs/sweeps/table2.yaml")
    ap.add_argument("--into", required=True, help="the sweep's output directory")
    ap.add_argument("--link", action="store_true", help="symlink the checkpoints instead of copying them")
    ap.add_argument("--seeds", help="as scripts/workflow.sh --seeds")
    ap.add_argument("--bin", default=sweep.default_bin())
    a = ap.parse_args()
    return sweep.main(["adopt", a.sweep, a.into, *a.src, "--bin", a.bin] + (["--link"] if a.link else [])
                      + (["--seeds", a.seeds] if a.seeds else []))


if __name__ == "__main__":
    sys.exit(main())
