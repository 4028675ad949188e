#!/usr/bin/env bash
# Quickstart: installs packages, builds, and runs the main job:
#   1. the Lee baseline (embedded `default`: env 1, air -> water, 0.25 m/s trajectory), 100 Table II trials;
#   2. a short DDPG training with the `results` preset (configs/experiments/table2/ddpg_env1.yaml,
#      100 episodes, seed 0, about 3 minutes on 2 cores) and its evaluation on both env-1 Table II
#      tests, 20 trials each. Measured on the development machine (task.rng_streams 2): air ->
#      water 20/20 and water -> air 20/20 for seed 0 (seed 1: 20/20 and 0/20; seed 2: 0/20 and
#      20/20 at episode 100): after 100 episodes an agent has learned one route or both, which
#      depends on the seed; the full 1000-episode training learns both (docs/findings.md);
#   3. the shipped env-1 DDPG navigator (models/navigator/) on both tests, 20 trials each: 20/20 and
#      20/20 (its manifest's 100 trials: 100 % and 100 %).
# Outputs go to out/quickstart/; out/quickstart/replay.html replays the Lee and DDPG flights in a
# browser (docs/viewer.md). QUICKSTART_SEED=N picks another training seed.
# It also installs the binary (`cmake --install build`), so that a new shell has `huauv` on the
# PATH: into /usr/local/bin as root, else into ~/.local/bin (on Debian's PATH at the next login
# once it exists); HUAUV_PREFIX=DIR installs into DIR/bin instead.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh
./scripts/build.sh
PREFIX="${HUAUV_PREFIX:-$([ "$(id -u)" = 0 ] && echo /usr/local || echo "$HOME/.local")}"
cmake --install build --prefix "$PREFIX" >/dev/null
echo "quickstart: installed $PREFIX/bin/huauv ($("$PREFIX/bin/huauv" --version))"
case ":$PATH:" in
  *":$PREFIX/bin:"*) ;;
  *) echo "quickstart: $PREFIX/bin is not on this shell's PATH; add it: export PATH=\"$PREFIX/bin:\$PATH\"" ;;
esac
OUT=out/quickstart
SEED="${QUICKSTART_SEED:-0}"
CFG=configs/experiments/table2/ddpg_env1.yaml
mkdir -p "$OUT"
rm -rf "$OUT/ddpg_train"
build/apps/huauv eval default --trials 100 --out "$OUT/lee_default.h5"
build/apps/huauv train "$CFG" --episodes 100 --seed "$SEED" --out "$OUT/ddpg_train"
for t in air_water water_air; do
  build/apps/huauv eval "$CFG" --test "$t" --checkpoint "$OUT/ddpg_train/checkpoint.bin" --trials 20 --seed 1000 \
    --out "$OUT/ddpg_eval_$t.h5"
done
# A trained agent beside the short training: the shipped env-1 DDPG navigator (models/navigator/,
# results/navigator/), trained over the whole tank, on both tests; about a second.
NAV=models/navigator/nav_ddpg_env1_s1.policy
for t in air_water water_air; do
  build/apps/huauv eval --policy "$NAV" --test "$t" --trials 20 --seed 1000 --out "$OUT/navigator_eval_$t.h5"
done
# The flights to look at: one page, opened from file:// in a browser (docs/viewer.md).
build/apps/huauv view "$OUT/lee_default.h5" "$OUT/ddpg_eval_air_water.h5" "$OUT/ddpg_eval_water_air.h5" \
  "$OUT/navigator_eval_air_water.h5" "$OUT/navigator_eval_water_air.h5" --out "$OUT/replay.html"
echo "quickstart: results in $OUT (see docs/hdf5_schema.md; scripts/read_h5_example.py prints them; open $OUT/replay.html)"
