#!/usr/bin/env bash
# Builds the .deb with CPack from a complete build folder and checks it as a user gets it:
# its file list and control fields (dpkg-deb -c / -I), the desktop file and the AppStream
# metainfo inside it, and the installed programs running from an unpacked copy, where they must
# find their resources under that prefix (not in the source tree).
# Usage: check_deb.sh BUILD_DIR VERSION
set -euo pipefail
build_dir=$1
version=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "check_deb: $*" >&2; exit 1; }

(cd "$build_dir" && cpack -G DEB -B "$work/out" >"$work/cpack.log" 2>&1) \
  || { cat "$work/cpack.log" >&2; fail "cpack failed"; }
deb=$(ls "$work"/out/*.deb 2>/dev/null | head -n 1)
[[ -n "$deb" ]] || fail "cpack made no .deb"
[[ "$(basename "$deb")" == "handguide_${version}_amd64.deb" ]] || fail "unexpected name $(basename "$deb")"

dpkg-deb -c "$deb" | awk '{print $6}' | sed 's|^\./|/|' >"$work/files"
for f in /usr/bin/handguide /usr/bin/handguide-cli \
         /usr/share/handguide/robots/kr5_arc/urdf/kr5_arc.urdf \
         /usr/share/handguide/scans/demo_cell.ply \
         /usr/share/handguide/web/index.html \
         /usr/share/handguide/translations/handguide_de.qm \
         /usr/share/applications/handguide.desktop \
         /usr/share/metainfo/io.github.handguide.HandGuide.metainfo.xml \
         /usr/share/icons/hicolor/scalable/apps/handguide.svg \
         /usr/share/mime/packages/handguide-cell.xml; do
  grep -qx -- "$f" "$work/files" || fail "the package lacks $f"
done
if grep -q '\.py$\|/screenshot\.png$\|\.map$' "$work/files"; then
  fail "the package holds build-only files: $(grep '\.py$\|/screenshot\.png$\|\.map$' "$work/files" | head -n 3)"
fi
mesh_count=$(grep -c '^/usr/share/handguide/robots/kr5_arc/meshes/.*\.\(stl\|dae\)$' "$work/files" || true)
[[ "$mesh_count" -gt 0 ]] || fail "the package holds no KR 5 meshes"

info=$(dpkg-deb -I "$deb")
field() { dpkg-deb -f "$deb" "$1"; }
[[ "$(field Package)" == handguide ]] || fail "Package: $(field Package)"
[[ "$(field Version)" == "$version" ]] || fail "Version: $(field Version), want $version"
[[ "$(field Architecture)" == amd64 ]] || fail "Architecture: $(field Architecture)"
depends=$(field Depends)
for d in libc6 libstdc++6 libqt6widgets6 libqt6opengl6 libqt6websockets6 libqt6httpserver6 \
         libassimp5 liburdfdom-model libopencv-objdetect qt6-qpa-plugins qt6-translations-l10n; do
  grep -q "\b$d" <<<"$depends" || fail "Depends lacks $d: $depends"
done
grep -q '^ Description: ' <<<"$info" || fail "no Description"

dpkg-deb -x "$deb" "$work/root"
desktop-file-validate "$work/root/usr/share/applications/handguide.desktop" \
  || fail "desktop-file-validate"
appstreamcli validate --no-net \
  "$work/root/usr/share/metainfo/io.github.handguide.HandGuide.metainfo.xml" >/dev/null \
  || fail "appstreamcli validate"

# The unpacked programs run and find the KR 5 under their own prefix: rename the robot there.
urdf="$work/root/usr/share/handguide/robots/kr5_arc/urdf/kr5_arc.urdf"
sed -i '0,/<robot name="[^"]*"/s//<robot name="installed_copy"/' "$urdf"
grep -q '<robot name="installed_copy"' "$urdf" || fail "cannot mark the unpacked URDF"
env -u HANDGUIDE_RESOURCE_DIR "$work/root/usr/bin/handguide-cli" --version >"$work/v" \
  || fail "handguide-cli --version failed"
[[ "$(cat "$work/v")" == "handguide-cli $version" ]] || fail "handguide-cli --version: $(cat "$work/v")"
QT_QPA_PLATFORM=offscreen "$work/root/usr/bin/handguide" --version >"$work/v" \
  || fail "handguide --version failed"
[[ "$(cat "$work/v")" == "handguide $version" ]] || fail "handguide --version: $(cat "$work/v")"
robot=$(env -u HANDGUIDE_RESOURCE_DIR "$work/root/usr/bin/handguide-cli" model info \
          | grep -o '"robot": *"[^"]*"' || true)
[[ "$robot" == *'"installed_copy"'* ]] \
  || fail "the unpacked handguide-cli did not use its prefix's KR 5 (got: $robot)"
echo "check_deb: $(basename "$deb") is complete ($(wc -l <"$work/files") entries; Depends: $depends)"
