#!/usr/bin/env bash
# test_report_browser.sh CASE AERONDT SOURCE_DIR WORK_DIR
# report.html in headless Chromium (Debian's `chromium`): the page must run
# without a JavaScript error (it catches window.onerror, unhandled
# rejections and console.error into <body data-js-errors> and #js-errors),
# draw one marker per target of report.json (<body data-markers>) and a row
# per target, and leave a screenshot in WORK_DIR.
#   survey   fly missions/duct_survey.xml (aerondt run writes report.html)
#   module   only three.js's ES-module build (three.module.js) available;
#            a failed target whose reason holds </script>, quotes and <!--
#            is added to report.json before `aerondt report` builds the
#            page: it must show the reason as text and run none of it
#   nolibs   neither three.js nor chart.js: the page is still written, says
#            what is missing, has no 3D view and no error
# Exit 77 (skipped) without chromium or, for survey/module, without
# libjs-three and libjs-chart.js.
set -u
case_name=$1 aerondt=$2 src=$3 work=$4
fail() { echo "FAIL ($case_name): $*" >&2; exit 1; }
skip() { echo "SKIP ($case_name): $*"; exit 77; }

chromium=$(command -v chromium || command -v chromium-browser || true)
[ -n "$chromium" ] || skip "no chromium on PATH (Debian package chromium; tools/setup-deps installs it)"
js=/usr/share/javascript
if [ "$case_name" != nolibs ]; then
  [ -f $js/three/three.min.js ] || [ -f $js/three/build/three.min.js ] || [ -f $js/three/three.module.js ] ||
    skip "no three.js under $js/three (Debian package libjs-three)"
  [ -f $js/chart.js/chart.min.js ] || [ -f $js/chart.js/chart.js ] ||
    skip "no chart.js under $js/chart.js (Debian package libjs-chart.js)"
fi

rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1

# browse PAGE SHOT [HASH]: dumps the DOM after the scripts ran into dom.html.
browse() {
  local page=$1 shot=$2 hash=${3:-}
  rm -f dom.html "$shot"
  # A fresh profile per run; chromium can hang, hence the timeout.
  timeout 60 "$chromium" --headless=new --no-sandbox --enable-unsafe-swiftshader --disable-gpu-sandbox \
    --user-data-dir="$work/profile" --no-first-run --disable-extensions \
    --virtual-time-budget=5000 --window-size=1280,900 --hide-scrollbars \
    --screenshot="$shot" --dump-dom "file://$page${hash:+#$hash}" > dom.html 2> chromium.log
  local rc=$?
  [ "$rc" -eq 0 ] || fail "chromium exit $rc on $page (see $work/chromium.log): $(tail -3 chromium.log)"
  [ -s dom.html ] || fail "chromium dumped no DOM for $page"
  [ -s "$shot" ] || fail "chromium wrote no screenshot $shot"
}
# attr NAME: the value of <body NAME="..."> in dom.html.
# (The template's own <body> has data-markers first; the attribute values
# hold no '>' since the serializer escapes it or no value has one.)
attr() { grep -o '<body data-markers="[^>]*>' dom.html | head -1 | grep -o " $1=\"[^\"]*\"" | sed 's/.*="\(.*\)"/\1/'; }
check_page() {  # check_page TARGETS [MARKERS]
  local n=$1 markers=${2:-$1}
  [ "$(attr data-ready)" = 1 ] || fail "the page's script did not finish (data-ready '$(attr data-ready)'); errors: $(errors)"
  [ "$(attr data-js-errors)" = 0 ] || fail "$(attr data-js-errors) JavaScript error(s): $(errors)"
  [ "$(attr data-markers)" = "$markers" ] || fail "$(attr data-markers) markers drawn, expected $markers"
  [ "$(attr data-rows)" = "$n" ] || fail "$(attr data-rows) table rows, expected $n"
}
errors() { sed -n 's/.*<pre id="js-errors"[^>]*>\([^<]*\).*/\1/p' dom.html | head -5; }
targets_in() { grep -c '"target_id"' "$1"; }

case $case_name in
  survey)
    "$aerondt" run "$src/missions/duct_survey.xml" --out duct -q > run.txt 2> run.err; rc=$?
    [ "$rc" -le 1 ] || fail "aerondt run: exit $rc: $(cat run.err)"
    [ -f duct/report.html ] || fail "aerondt run wrote no report.html: $(cat run.err)"
    grep -q "report.html" run.txt || fail "aerondt run does not name report.html: $(cat run.txt)"
    ! grep -q "warning" run.err || fail "aerondt run warned: $(cat run.err)"
    [ ! -e duct/experiment.png ] || fail "a survey of several targets drew the single-target figure"
    n=$(targets_in duct/report.json)
    [ "$n" -ge 2 ] || fail "report.json has $n targets"
    browse "$work/duct/report.html" "$work/report.png"
    check_page "$n"
    [ "$(attr data-charts)" -ge 2 ] || fail "$(attr data-charts) charts, expected the histogram and the card's"
    grep -q "points shown" dom.html || fail "the page shows no map points"
    [ "$(stat -c %s report.png)" -gt 20000 ] || fail "the screenshot is suspiciously small (blank?)"
    ;;
  module)
    # Only three.js's ES-module build, and a failed target whose reason would
    # break out of the <script> holding the data if it were not escaped.
    "$aerondt" run "$src/missions/duct_survey.xml" --out duct -q --no-plots > run.txt 2> run.err; rc=$?
    [ "$rc" -le 1 ] || fail "aerondt run: exit $rc: $(cat run.err)"
    [ ! -e duct/report.html ] || fail "--no-plots wrote report.html"
    n=$(targets_in duct/report.json)
    python3 - duct/report.json <<'EOF' || fail "could not edit report.json"
import json, sys
p = sys.argv[1]
r = json.load(open(p))
t = dict(r["targets"][0])
t.update(target_id='evil "quoted" & co', status="failed", thickness_mm=None, quality=None,
         reason="</script><script>document.body.setAttribute('data-pwned','1')</script> \"q\" & <!-- <script>",
         position=[t["position"][0], t["position"][1] + 0.1, t["position"][2] - 0.1])
r["targets"].append(t)
json.dump(r, open(p, "w"), indent=2)
EOF
    mod=$js/three/three.module.js
    [ -f "$mod" ] || mod=$js/three/build/three.module.js
    [ -f "$mod" ] || skip "no three.module.js in libjs-three"
    mkdir -p jsdir/three && ln -s "$mod" jsdir/three/three.module.js && ln -s "$js/chart.js" jsdir/chart.js
    AERONDT_JAVASCRIPT_DIR="$work/jsdir" "$aerondt" report duct --mission "$src/missions/duct_survey.xml" -q \
      > report.txt 2> report.err || fail "aerondt report: $(cat report.err)"
    grep -q 'id="three-module"' duct/report.html || fail "the page does not carry the module build"
    browse "$work/duct/report.html" "$work/report_module.png" evil%20%22quoted%22%20%26%20co
    check_page "$((n + 1))"
    [ -z "$(attr data-pwned)" ] || fail "the failure reason ran as script"
    [ "$(attr data-selected)" = 'evil &quot;quoted&quot; &amp; co' ] ||
      fail "the failed target was not selected from the URL (data-selected '$(attr data-selected)')"
    grep -q 'Why: &lt;/script&gt;&lt;script&gt;document.body.setAttribute' dom.html ||
      fail "the card does not show the failure reason as text"
    ;;
  nolibs)
    "$aerondt" run "$src/missions/paper_single_point.xml" --out single -q --no-plots > run.txt 2> run.err; rc=$?
    [ "$rc" -le 1 ] || fail "aerondt run: exit $rc: $(cat run.err)"
    mkdir -p empty
    AERONDT_JAVASCRIPT_DIR="$work/empty" "$aerondt" report single -q > report.txt 2> report.err ||
      fail "aerondt report without the libraries failed: $(cat report.err)"
    grep -q "libjs-three" report.err || fail "no warning naming libjs-three: $(cat report.err)"
    grep -q "libjs-chart.js" report.err || fail "no warning naming libjs-chart.js: $(cat report.err)"
    browse "$work/single/report.html" "$work/report_nolibs.png"
    check_page "$(targets_in single/report.json)" 0
    grep -q "The 3D view needs three.js: install the Debian package libjs-three" dom.html ||
      fail "the page does not say that the 3D view needs libjs-three"
    ;;
  *) fail "unknown case" ;;
esac
echo "ok ($case_name): $(attr data-markers) markers, $(attr data-charts) charts, no JavaScript error; screenshot in $work"
