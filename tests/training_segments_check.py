#!/usr/bin/python3
"""CTest: scripts/analysis/training_segments.py against segment counts worked out by hand."""
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRIPT = os.path.join(ROOT, "scripts", "analysis", "training_segments.py")
sys.path.insert(0, os.path.join(ROOT, "scripts", "analysis"))
import training_segments as ts  # noqa: E402

# Episode 0 (even: first target in water), 3 arrivals, then a range collision:
#   start->water arrived, water->air arrived, air->water arrived, water->air unfinished (range).
# Episode 1 (odd: first target in air), 2 arrivals, then a time-out:
#   start->air arrived, air->water arrived, water->air unfinished (time-out).
# Episode 2 (even), no arrival, floor collision: start->water unfinished (floor).
episode, arrivals, collision, cause = [0, 1, 2], [3, 2, 0], [1, 0, 1], [1, 0, 2]
started, arrived, ended = ts.segment_counts(episode, arrivals, collision, cause, teleport=False)
assert started == {"start->water": 2, "start->air": 1, "water->air": 3, "air->water": 2}, started
assert arrived == {"start->water": 1, "start->air": 1, "water->air": 1, "air->water": 2}, arrived
assert ended["water->air"] == {"timeout": 1, "range": 1, "floor": 0, "ceiling": 0, "contact": 0}
assert ended["start->water"]["floor"] == 1
# With teleport every segment starts at the start pose; the media still alternate.
started, arrived, _ = ts.segment_counts(episode, arrivals, collision, cause, teleport=True)
assert started == {"start->water": 4, "start->air": 4, "water->air": 0, "air->water": 0}, started
assert arrived == {"start->water": 3, "start->air": 2, "water->air": 0, "air->water": 0}, arrived

with tempfile.TemporaryDirectory() as d:
    def write(path, kind, teleport):
        with h5py.File(path, "w") as f:
            f.attrs["kind"] = kind
            f.attrs["config"] = f"task: {{teleport_on_arrival: {str(teleport).lower()}}}\n"
            g = f.create_group("episodes")
            # Episode 3 is a deterministic evaluation episode and is left out by default.
            for name, v in {"episode": [0, 1, 2, 3], "arrivals": arrivals + [5], "collision": collision + [0],
                            "collision_cause": cause + [0], "eval": [0, 0, 0, 1]}.items():
                g.create_dataset(name, data=np.array(v, dtype=np.int32))
    run = os.path.join(d, "run")
    os.mkdir(run)
    write(os.path.join(run, "train.h5"), "train", False)
    out = subprocess.run([sys.executable, SCRIPT, run, "--block", "2"], capture_output=True, text=True, check=True).stdout
    assert "| run | 0–1 | water->air | 3 | 1 (33.3) | 1 / 1 / 0 / 0 / 0 |" in out, out
    assert "| run | 2–3 | start->water | 1 | 0 (0.0) | 0 / 0 / 1 / 0 / 0 |" in out, out
    assert "| run | all 3 | water->air | 3 | 1 (33.3) | 1 / 1 / 0 / 0 / 0 |" in out, out
    # The evaluation episode alone (odd, 5 arrivals, time-out): start->air arrived, then
    # air->water, water->air, air->water, water->air arrived, and air->water unfinished.
    out = subprocess.run([sys.executable, SCRIPT, run, "--episodes", "eval", "--block", "10"],
                         capture_output=True, text=True, check=True).stdout
    assert "| run | 0–3 | water->air | 2 | 2 (100.0) | 0 / 0 / 0 / 0 / 0 |" in out, out
    assert "| run | 0–3 | air->water | 3 | 2 (66.7) | 1 / 0 / 0 / 0 / 0 |" in out and "all" not in out, out
    write(os.path.join(d, "tele.h5"), "train", True)
    out = subprocess.run([sys.executable, SCRIPT, os.path.join(d, "tele.h5")], capture_output=True, text=True, check=True).stdout
    assert "(teleport)" in out and "water->air" not in out, out
    write(os.path.join(d, "eval.h5"), "eval", False)
    r = subprocess.run([sys.executable, SCRIPT, os.path.join(d, "eval.h5")], capture_output=True, text=True)
    assert r.returncode != 0 and "is not a training file" in r.stderr, (r.returncode, r.stderr)
    r = subprocess.run([sys.executable, SCRIPT, run, "--block", "0"], capture_output=True, text=True)
    assert r.returncode != 0 and "--block must be positive" in r.stderr, r.stderr
print("training_segments: ok")
