#!/usr/bin/env bash
# test_setup_deps.sh SETUP_DEPS WORK_DIR
# Runs tools/setup-deps on a "machine" where no package is installed (a fake
# dpkg-query), with a fake apt-get that records its arguments, as root and as
# a user with (fake) sudo, and as a user without sudo; then on a machine where
# everything is installed. Asserts what would have been run.
set -euo pipefail
setup=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; [ -f "$work/calls.log" ] && { echo "--- calls.log" >&2; cat "$work/calls.log" >&2; }; exit 1; }

packages=$("$setup" --list | tr '\n' ' ' | sed 's/ $//')
[ -n "$packages" ] || fail "setup-deps --list printed nothing"

# make_bin DIR UID INSTALLED(yes|no) WITH_SUDO(yes|no)
make_bin() {
  local bin=$1 uid=$2 installed=$3 with_sudo=$4
  rm -rf "$bin"; mkdir -p "$bin"
  cat > "$bin/id" <<EOS
#!/bin/sh
if [ "\$1" = "-u" ]; then echo $uid; else echo "uid=$uid"; fi
EOS
  if [ "$installed" = yes ]; then
    printf '#!/bin/sh\nprintf "install ok installed"\n' > "$bin/dpkg-query"
  else
    printf '#!/bin/sh\necho "dpkg-query: no packages found matching $3" >&2\nexit 1\n' > "$bin/dpkg-query"
  fi
  cat > "$bin/apt-get" <<EOS
#!/bin/sh
echo "apt-get DEBIAN_FRONTEND=\${DEBIAN_FRONTEND:-} \$*" >> "$work/calls.log"
EOS
  if [ "$with_sudo" = yes ]; then
    cat > "$bin/sudo" <<EOS
#!/bin/sh
echo "sudo \$*" >> "$work/calls.log"
exec env "\$@"
EOS
  fi
  chmod +x "$bin"/*
}

# PATH: the fakes, then only what the script itself needs (bash, grep, ...),
# so a real sudo or apt-get on the machine can never be reached.
sysbin="$work/sys"
mkdir -p "$sysbin"
for tool in bash sh env grep printf echo cat tr sed dirname; do
  p=$(command -v "$tool" || true)
  [ -n "$p" ] && [ "${p#/}" != "$p" ] && ln -sf "$p" "$sysbin/$tool"
done

run() {  # run NAME -> exit code in $rc, output in $work/NAME.out
  local name=$1
  rm -f "$work/calls.log"
  set +e
  PATH="$work/$name:$sysbin" "$setup" > "$work/$name.out" 2>&1
  rc=$?
  set -e
}

# 1. As root, nothing installed: apt-get directly, never sudo.
make_bin "$work/root" 0 no no
run root
[ "$rc" -eq 0 ] || fail "as root: exit $rc: $(cat "$work/root.out")"
grep -q "installing as root" "$work/root.out" || fail "as root: does not say what it does"
grep -qx "apt-get DEBIAN_FRONTEND=noninteractive update -qq" "$work/calls.log" || fail "as root: no apt-get update"
grep -qx "apt-get DEBIAN_FRONTEND=noninteractive install -y -qq --no-install-recommends $packages" "$work/calls.log" \
  || fail "as root: apt-get install is not called with every package"
! grep -q '^sudo' "$work/calls.log" || fail "as root: sudo was used"

# 2. As a user with sudo: the same calls through sudo, keeping DEBIAN_FRONTEND.
make_bin "$work/user" 1000 no yes
run user
[ "$rc" -eq 0 ] || fail "with sudo: exit $rc: $(cat "$work/user.out")"
grep -q "through sudo" "$work/user.out" || fail "with sudo: does not say what it does"
grep -qx "sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $packages" "$work/calls.log" \
  || fail "with sudo: install not run through sudo"
grep -qx "apt-get DEBIAN_FRONTEND=noninteractive install -y -qq --no-install-recommends $packages" "$work/calls.log" \
  || fail "with sudo: apt-get install did not get every package"

# 3. A user without sudo: a clear error naming the packages, nothing run.
make_bin "$work/nosudo" 1000 no no
run nosudo
[ "$rc" -ne 0 ] || fail "without sudo: exit 0"
grep -q "no sudo" "$work/nosudo.out" || fail "without sudo: unclear message: $(cat "$work/nosudo.out")"
grep -q "libpcl-dev" "$work/nosudo.out" || fail "without sudo: the missing packages are not named"
[ ! -f "$work/calls.log" ] || fail "without sudo: something was run"

# 4. Everything installed: nothing to do, nothing run.
make_bin "$work/all" 0 yes no
run all
[ "$rc" -eq 0 ] || fail "all installed: exit $rc"
grep -q "packages present" "$work/all.out" || fail "all installed: $(cat "$work/all.out")"
[ ! -f "$work/calls.log" ] || fail "all installed: apt-get was run"

echo "setup-deps: OK as root, through sudo, without sudo, with everything installed"
