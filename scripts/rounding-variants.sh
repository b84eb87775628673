#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Solves a problem file under rounding-level variants of its settings (communication points
# +-1, +-2 around the file's; ode_tolerance x0.8 ... x1.2; tolerance /10) and counts the
# solves within the file's [reference] tolerance and within an iteration budget. A result
# that holds on the file but not on its variants is luck, not a mechanism (docs/slsqp.md, R3).
# Usage: scripts/rounding-variants.sh FILE [TOMP_BINARY] [MAX_ITERATIONS=150]
set -euo pipefail
file=${1:?usage: scripts/rounding-variants.sh FILE [TOMP_BINARY] [MAX_ITERATIONS]}
tomp=${2:-build/release/apps/tomp/tomp}
budget=${3:-150}
# The file's own settings (the defaults of docs/problem-files.md where it has none).
setting() { sed -n "s/^$1 *= *\([^ #]*\).*/\1/p" "$file" | head -1; }
points=$(setting communication_points); points=${points:-41}
ode=$(setting ode_tolerance); ode=${ode:-1e-8}
tol=$(setting tolerance); tol=${tol:-1e-6}
variants=("" "communication_points=$((points - 2))" "communication_points=$((points - 1))"
          "communication_points=$((points + 1))" "communication_points=$((points + 2))")
for factor in 0.8 0.9 1.1 1.2; do
  variants+=("ode_tolerance=$(awk -v a="$ode" -v f="$factor" 'BEGIN {printf "%.3g", a * f}')")
done
variants+=("tolerance=$(awk -v a="$tol" 'BEGIN {printf "%.3g", a / 10}')")
within=0
fast=0
printf "%-28s %-18s %-18s %5s  %s\n" "variant" "status" "objective" "iter" "verdict"
for variant in "${variants[@]}"; do
  args=(solve -q "$file")
  [[ -n "$variant" ]] && args+=(--set "$variant")
  out=$("$tomp" "${args[@]}" 2>&1 || true)
  status=$(awk '/^status:/ {print $2}' <<<"$out")
  objective=$(awk '/^objective:/ {print $2}' <<<"$out")
  iterations=$(awk '/^iterations:/ {print $2}' <<<"$out")
  verdict=$(grep -oE "within tolerance|better than the reference|outside the tolerance|not converged" <<<"$out" || echo "no reference")
  [[ "$verdict" == "within tolerance" || "$verdict" == "better than the reference" ]] && within=$((within + 1))
  [[ -n "$iterations" && "$iterations" -le "$budget" ]] && fast=$((fast + 1))
  printf "%-28s %-18s %-18s %5s  %s\n" "[${variant:-the file}]" "$status" "$objective" "$iterations" "$verdict"
done
echo "within tolerance ${within} of ${#variants[@]}; at most ${budget} iterations ${fast} of ${#variants[@]}"
