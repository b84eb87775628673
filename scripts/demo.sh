#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# tomp's demo (make demo): the constrained brachistochrone of Kraft (1994), Section 4.1, solved
# from its problem file by the command line, with a plot and a JSON result in results/.
set -euo pipefail
build=${1:-build/release}
tomp="$build/apps/tomp/tomp"
if [ ! -x "$tomp" ]; then
  echo "demo: $tomp is not built (run make build)" >&2
  exit 1
fi
mkdir -p results
echo "tomp demo: the brachistochrone with the state constraint y <= 0.4 x + 0.2 (Kraft 1994, Section 4.1)"
echo "\$ tomp solve examples/brachistochrone-constrained.toml --plot results/brachistochrone.svg --json results/brachistochrone.json"
status=0
"$tomp" solve examples/brachistochrone-constrained.toml \
  --plot results/brachistochrone.svg --json results/brachistochrone.json || status=$?
echo
echo "result files:"
echo "  plot:   $(pwd)/results/brachistochrone.svg"
echo "  result: $(pwd)/results/brachistochrone.json"
if [ -x "$build/examples/brachistochrone" ]; then
  echo "The same problem written in C++: examples/brachistochrone.cpp (run $build/examples/brachistochrone)"
fi
exit "$status"
