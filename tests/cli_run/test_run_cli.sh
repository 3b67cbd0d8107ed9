#!/usr/bin/env bash
# test_run_cli.sh CASE AERONDT MISSION WORKDIR: one check of `aerondt run`.
set -u
case_name=$1 aerondt=$2 mission=$3 work=$4
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fail() { echo "FAIL ($case_name): $*" >&2; exit 1; }

case $case_name in
  out_shell_syntax)
    # Quotes, `;` and `$()` in --out: with a shell command line the plot step
    # would run `touch PWNED_*` here. With an argv nothing runs.
    out="o'; touch PWNED_1; '\$(touch PWNED_2)\"; touch PWNED_3; \""
    "$aerondt" run "$mission" --out "$out" -q; rc=$?
    [ "$rc" -eq 0 ] || fail "exit code $rc, expected 0 (the target measured)"
    for f in PWNED_1 PWNED_2 PWNED_3; do [ ! -e "$f" ] || fail "a command ran: $f exists"; done
    [ "$(ls -A | wc -l)" -eq 1 ] || fail "files beside --out: $(ls -A)"
    [ -f "$out/report.json" ] || fail "no report.json in the folder named as given"
    if [ -x /usr/bin/python3 ]; then
      [ -f "$out/plot.log" ] || fail "the plot step did not run (no plot.log)"
    fi
    ;;
  out_not_empty)
    mkdir full && echo keep > full/notes.txt
    "$aerondt" run "$mission" --out full -q --no-plots 2> err.txt; rc=$?
    [ "$rc" -eq 2 ] || fail "exit code $rc, expected 2 for a non-empty --out"
    grep -q "is not empty" err.txt || fail "no reason given: $(cat err.txt)"
    [ "$(cat full/notes.txt)" = keep ] || fail "notes.txt changed"
    [ ! -e full/report.json ] && [ ! -e full/flight.csv ] || fail "something was flown into full/"
    "$aerondt" run "$mission" --out full -q --no-plots --force; rc=$?
    [ "$rc" -eq 0 ] || fail "--force: exit code $rc, expected 0"
    [ -f full/report.json ] || fail "--force: no report.json"
    # --resume of another mission's survey is refused before flying.
    other="$(dirname "$mission")/duct_survey.xml"
    "$aerondt" run "$other" --resume full -q --no-plots 2> err.txt; rc=$?
    [ "$rc" -eq 2 ] || fail "--resume of another mission: exit code $rc, expected 2"
    grep -q "refusing to mix" err.txt || fail "--resume of another mission: $(cat err.txt)"
    touch afile
    "$aerondt" run "$mission" --out afile -q --no-plots 2> /dev/null; rc=$?
    [ "$rc" -eq 2 ] || fail "--out naming a file: exit code $rc, expected 2"
    ;;
  sigterm|sighup)
    sig=TERM; [ "$case_name" = sighup ] && sig=HUP
    "$aerondt" run "$mission" --out out -q --no-plots --realtime > stdout.txt 2>&1 &
    pid=$!
    sleep 4
    kill -0 "$pid" 2> /dev/null || fail "the run ended before the signal: $(cat stdout.txt)"
    kill -s "$sig" "$pid"
    wait "$pid"; rc=$?
    [ "$rc" -eq 130 ] || fail "SIG$sig: exit code $rc, expected 130: $(cat stdout.txt)"
    grep -q "stopped by the user" stdout.txt || fail "SIG$sig: not a user stop: $(cat stdout.txt)"
    [ -f out/report.json ] && [ -f out/flight.csv ] || fail "SIG$sig: the record is incomplete"
    ;;
  map_override)
    # --map replaces the mission's <Map file> (a fresh scan): the run loads it.
    # MISSION has no <Map>: --map is refused; a mission with one is built here.
    "$aerondt" run "$mission" --map "$mission" --out nomap -q --no-plots 2> err.txt; rc=$?
    [ "$rc" -eq 2 ] || fail "--map on a mission without <Map>: exit code $rc, expected 2"
    grep -q "declares no <Map>" err.txt || fail "no reason given: $(cat err.txt)"
    "$aerondt" run "$mission" --map missing.pcd --out nofile -q --no-plots 2> err.txt; rc=$?
    [ "$rc" -ne 0 ] || fail "--map of a missing file: exit code 0"
    [ ! -e nofile/flight.csv ] || fail "--map of a missing file: something was flown"
    "$aerondt" sim scan paper_duct --out fresh.pcd > /dev/null || fail "sim scan failed"
    src=$(dirname "$mission")
    sed "s|<NdtSensor|<Map component=\"octomap_ingest\" file=\"$src/../maps/paper_duct.pcd\" resolution_m=\"0.05\"/>\n  <NdtSensor|" \
      "$mission" > with_map.xml
    grep -q '<Map ' with_map.xml || fail "could not add a <Map> to the mission"
    "$aerondt" run with_map.xml --map fresh.pcd --out run --no-plots 2> err.txt; rc=$?
    [ "$rc" -eq 0 ] || fail "--map fresh.pcd: exit code $rc, expected 0: $(tail -5 err.txt)"
    grep -q "loading map fresh.pcd" err.txt || fail "the mission's map was loaded, not --map's: $(grep -i map err.txt)"
    ;;
  *) fail "unknown case" ;;
esac
echo "ok ($case_name)"
