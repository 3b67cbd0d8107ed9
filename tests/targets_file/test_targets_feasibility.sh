#!/usr/bin/env bash
# test_targets_feasibility.sh AERONDT SCAN WORKDIR: `aerondt targets` checks
# every extracted target's feasibility on the map (mission/feasibility.hpp)
# and keeps the ones that fail in the targets file with the reason
# (<meta key="infeasible">), in the CSV's infeasible column and in the
# summary's count; --no-feasibility marks none.
set -u
aerondt=$1 scan=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fail() { echo "FAIL: $*" >&2; exit 1; }

"$aerondt" targets "$scan" --out t.xml > out.txt 2> err.txt || fail "exit code $?: $(cat err.txt)"
n_xml=$(grep -c 'key="infeasible"' t.xml)
n_ok=$(grep -c 'key="infeasible" value="infeasible: cage ' t.xml)
n_sum=$(python3 -c 'import json; print(json.load(open("t_summary.json"))["infeasible"])')
n_csv=$(python3 -c '
import csv
rows = list(csv.DictReader(open("t.csv")))
print(sum(1 for r in rows if r["infeasible"]))')
n_all=$(grep -c '<target ' t.xml)
[ "$n_xml" -ge 1 ] || fail "no target marked infeasible in the duct room ($n_all targets)"
[ "$n_xml" -lt "$n_all" ] || fail "every target ($n_all) infeasible"
[ "$n_ok" -eq "$n_xml" ] || fail "$n_xml marked, $n_ok with a reason 'infeasible: cage ...'"
[ "$n_sum" -eq "$n_xml" ] || fail "summary says $n_sum, the file marks $n_xml"
[ "$n_csv" -eq "$n_xml" ] || fail "the CSV marks $n_csv, the file $n_xml"
grep -q "$n_xml infeasible on the map" out.txt || fail "not printed: $(cat out.txt)"
echo "$n_xml of $n_all targets infeasible"

"$aerondt" targets "$scan" --out u.xml --no-feasibility > /dev/null 2>&1 || fail "--no-feasibility: exit $?"
[ "$(grep -c 'key="infeasible"' u.xml)" -eq 0 ] || fail "--no-feasibility still marked targets"
[ "$(grep -c '<target ' u.xml)" -eq "$n_all" ] || fail "--no-feasibility changed the targets"
exit 0
