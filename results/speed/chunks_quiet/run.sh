#!/bin/bash
# Chunks per thread of the 2-thread GEMM split (lib/rl/gemm.cpp, kChunksPerThread), measured
# 2026-12-25 on the 2-vCPU AMD EPYC (Zen 5) development machine with every other process stopped
# (SIGSTOP): two builds of commit 1b22a63 that differ only in that constant (huauv-c1: 1,
# huauv-c2: 2, the value before), 5 rounds, interleaved (c2 then c1 in rounds 1-2, c1 then c2 in 3-5).
C=configs/experiments/table2/paper/sac_env1.yaml
for r in 1 2 3 4 5; do
  for v in c1 c2; do
    ./huauv-$v bench $C --precision bf16 --seconds 1 --threads 2 --json > chunks${v#c}_$r.json
  done
done
