#!/usr/bin/env bash
# `cmake --install` into a temporary prefix, then examples/hello built against it with
# find_package(tpg) and run, and the installed Python module imported (issue 16).
#   tests/install_example.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
test -f "$tmp/prefix/lib/libtpg.a"
test -f "$tmp/prefix/include/tpg/evolve/trainer.hpp"
test -x "$tmp/prefix/bin/tpg"
cmake -S "$src/examples/hello" -B "$tmp/hello" -G Ninja -DCMAKE_PREFIX_PATH="$tmp/prefix" > "$tmp/configure.log"
cmake --build "$tmp/hello" > "$tmp/build.log"
out=$("$tmp/hello/hello" "$tmp/run")
echo "$out"
grep -q "champion of 5 generations" <<< "$out"
"$tmp/prefix/bin/tpg" eval "$tmp/run/champion.json" --episodes 3 --seed 0 | grep -q "^mean"
if ls "$tmp"/prefix/lib/python3/dist-packages/tpgr*.so > /dev/null 2>&1; then
  PYTHONPATH="$tmp/prefix/lib/python3/dist-packages" /usr/bin/python3 -c \
    "import tpgr; a = tpgr.load('$tmp/run/champion.json'); print('installed tpgr', tpgr.__version__, a.env_id)"
fi
