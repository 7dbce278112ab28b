#!/usr/bin/env bash
# scara-robot from the shell: outputs, CSV round trip, exit codes and messages.
# usage: scara_robot_cli_test.sh SCARA_ROBOT ROBOT_YAML
set -u
bin="$1"; robot="$2"
source "$(dirname "$0")/../expect.sh"

expect_code 0 "info" "$bin" info "$robot"
grep -Eq '^fingerprint  [0-9a-f]{64}$' "$tmp/out" || fail "info prints no fingerprint"
grep -q 'tool point 0..270 mm' "$tmp/out" || fail "info prints no reach annulus"

expect_code 0 "fk --csv" "$bin" fk "$robot" 10 -30 45 -10 --csv
[ "$(head -1 "$tmp/out")" = "x_mm,y_mm,z_mm,phi_deg" ] || fail "fk CSV header"
pose=$(sed -n 2p "$tmp/out")
IFS=, read -r x y z phi <<<"$pose"

expect_code 0 "ik --csv of the fk pose" "$bin" ik "$robot" "$x" "$y" "$z" "$phi" --csv
[ "$(head -1 "$tmp/out")" = "d1_mm,theta2_deg,theta3_deg,theta4_deg,goal1,goal2,goal3,goal4" ] || fail "ik CSV header"
IFS=, read -r d1 t2 t3 t4 g1 g2 g3 g4 <<<"$(sed -n 2p "$tmp/out")"
awk -v a="$t2" -v b="$t3" -v c="$t4" -v d="$d1" 'BEGIN {
  e = (a+30)^2 + (b-45)^2 + (c+10)^2 + (d-10)^2; exit !(e < 1e-18) }' || fail "ik did not return the fk joints: $d1 $t2 $t3 $t4"
# 10 mm = 2 revolutions of the lead screw; -30 deg on the MX-28 = 2048 - 341.33; 45 deg = 2048 + 512.
[ "$g1 $g2 $g3" = "8192 1707 2560" ] || fail "ik goal ticks: $g1 $g2 $g3"

expect_code 5 "ik beyond reach" "$bin" ik "$robot" 400 0 0 0
grep -q 'beyond the outer reach' "$tmp/err" || fail "unreachable reason missing"
[ -s "$tmp/out" ] && fail "unreachable pose printed joints"
expect_code 5 "ik joint limit" "$bin" ik "$robot" 85 0 0 0
grep -q 'theta3' "$tmp/err" || fail "joint limit not named"
expect_code 2 "bad number" "$bin" fk "$robot" 1 2 x 4
grep -q "THETA3_DEG must be a finite number" "$tmp/err" || fail "bad number not named"
expect_code 2 "nan" "$bin" ik "$robot" nan 0 0 0
expect_code 2 "bad elbow" "$bin" ik "$robot" 200 0 0 0 --elbow up
expect_code 2 "unknown command" "$bin" move "$robot"
expect_code 3 "missing file" "$bin" info /nonexistent.yaml
expect_code 0 "help" "$bin" --help
grep -q 'degrees' "$tmp/out" || fail "--help does not give units"

finish "$failures failed"
