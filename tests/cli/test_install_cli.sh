#!/usr/bin/env bash
# An installed reactdem (`cmake --install`) finds its plot scripts and builtin database beside
# itself (PREFIX/share/reactdem), also after the installation is moved: the plots are made by the
# installed scripts (a marker they write proves it), and `reactdem brine` reads the builtin data.
set -u
build=$1; out=$2
rm -rf "$out"; mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }
cmake --install "$build" --prefix "$out/prefix" > "$out/install.log" 2>&1 || { cat "$out/install.log"; fail "cmake --install"; }
for f in bin/reactdem share/reactdem/scripts/plot_history.py share/reactdem/scripts/plot_util.py \
         share/reactdem/data/reactdem_co2brine.dat; do
  [ -e "$out/prefix/$f" ] || fail "not installed: $f"
done
mv "$out/prefix" "$out/moved"
printf '\nopen(sys.argv[1] + "/installed_scripts_used", "w").close()\n' >> "$out/moved/share/reactdem/scripts/plot_history.py"
"$out/moved/bin/reactdem" run --out "$out/run" --set test.strain_limit=0.002 -q || fail "installed run"
[ -s "$out/run/compression.png" ] || fail "no compression.png from the installed binary"
[ -e "$out/run/installed_scripts_used" ] || fail "the plot came from the source tree, not from the installation"
"$out/moved/bin/reactdem" brine --nacl 1 --json > "$out/brine.json" || fail "installed brine"
grep -q '"database": ".*moved/share/reactdem/data/reactdem_co2brine.dat"' "$out/brine.json" || fail "builtin database not the installed one"
echo "install tests passed"
