#!/usr/bin/env python3
"""Stand-in for `huauv train` under a SLURM time limit: STEPS steps of DT seconds each, a hash chain
over the steps as the result. On SIGTERM it checkpoints at the next step boundary and exits 130
(as huauv train does); started again it resumes from the checkpoint. The result is therefore the
same however often the run is interrupted. Each start, interruption and finish is appended to
EVENTS, so the test can see that the time-limit signal and the retry really happened.
Usage: counter.py STEPS DT CHECKPOINT EVENTS OUTPUT
"""
import hashlib
import json
import os
import signal
import sys
import time

steps, dt = int(sys.argv[1]), float(sys.argv[2])
ckpt, events, output = sys.argv[3:6]
term = False


def on_term(signum, frame):
    global term
    term = True


def event(msg):
    with open(events, "a") as f:
        f.write(f"{msg}\n")


signal.signal(signal.SIGTERM, on_term)
step, value = 0, hashlib.sha256(b"huauv").hexdigest()
if os.path.exists(ckpt):
    with open(ckpt) as f:
        st = json.load(f)
    step, value = st["step"], st["value"]
event(f"start step={step} job={os.environ.get('SLURM_JOB_ID', '-')}")
while step < steps:
    if term:
        tmp = ckpt + ".tmp"
        with open(tmp, "w") as f:
            json.dump({"step": step, "value": value}, f)
        os.replace(tmp, ckpt)
        event(f"sigterm checkpoint step={step}")
        sys.exit(130)
    time.sleep(dt)
    value = hashlib.sha256(f"{value}:{step}".encode()).hexdigest()
    step += 1
with open(output, "w") as f:
    f.write(f"steps={step} value={value}\n")
event(f"finished step={step}")
