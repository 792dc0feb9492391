#!/usr/bin/env bash
# Finish the APK that `cargo quad-apk build --release --nosign` made:
#  1. repackage with android/AndroidManifest.xml instead of the generated manifest (ours
#     declares the SMS receiver, so SMS arrive with no activity running), carrying over
#     classes.dex and lib/<abi>/*.so;
#  2. store assets/default.sign uncompressed, so the app maps it in place (AAsset_getBuffer);
#  3. zipalign -p 4 and sign (apksigner), then verify.
#
# usage: android/finish-apk.sh IN.apk OUT.apk [--no-sign]
# env:   ANDROID_JAR  the platform jar to compile the manifest against
#                     (default $ANDROID_HOME/platforms/android-33/android.jar, else Debian's
#                     /usr/share/android-framework-res/framework-res.apk)
#        KEYSTORE, KS_PASS, KS_ALIAS  signing key (default ~/.android/debug.keystore, android,
#                     androiddebugkey; created with keytool if missing)
#        AAPT, ZIPALIGN, APKSIGNER  tools (default: from PATH, else $ANDROID_HOME/build-tools/*)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
die() { echo "finish-apk: $*" >&2; exit 1; }

[ $# -ge 2 ] || die "usage: $0 IN.apk OUT.apk [--no-sign]"
in="$1"; out="$2"; sign=1
[ "${3:-}" = "--no-sign" ] && sign=0
[ -f "$in" ] || die "$in: no such APK"

tool() { # NAME ENVVAR
  local v="${!2:-}"
  if [ -n "$v" ]; then echo "$v"; return; fi
  if command -v "$1" >/dev/null 2>&1; then command -v "$1"; return; fi
  if [ -n "${ANDROID_HOME:-}" ]; then
    local t; t="$(ls -d "$ANDROID_HOME"/build-tools/*/"$1" 2>/dev/null | sort -V | tail -1)"
    [ -n "$t" ] && { echo "$t"; return; }
  fi
  die "$1 not found (install the SDK build-tools, or Debian's package $1)"
}
aapt="$(tool aapt AAPT)"
zipalign="$(tool zipalign ZIPALIGN)"

jar="${ANDROID_JAR:-}"
if [ -z "$jar" ] && [ -n "${ANDROID_HOME:-}" ] && [ -f "$ANDROID_HOME/platforms/android-33/android.jar" ]; then
  jar="$ANDROID_HOME/platforms/android-33/android.jar"
fi
[ -z "$jar" ] && [ -f /usr/share/android-framework-res/framework-res.apk ] && jar=/usr/share/android-framework-res/framework-res.apk
[ -n "$jar" ] && [ -f "$jar" ] || die "no platform jar: set ANDROID_JAR (android-33/android.jar)"

tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/in"
if command -v unzip >/dev/null 2>&1; then
  (cd "$tmp/in" && unzip -q "$in")
else
  python3 -m zipfile -e "$in" "$tmp/in"
fi

# 1.+2. A fresh package from the reference manifest and the assets, the dictionary stored
# (-0 sign; aapt also stores entries that do not shrink). Editing the old zip in place would
# leave holes that zipalign rejects.
"$aapt" package -f -M "$here/AndroidManifest.xml" -I "$jar" -A "$here/assets" -0 sign \
  -F "$tmp/app.apk" >/dev/null
# Carry over the code cargo-quad-apk built: classes.dex and lib/<abi>/*.so (not its manifest,
# resources, assets or old signature).
n=0
while IFS= read -r f; do
  (cd "$tmp/in" && "$aapt" add "$tmp/app.apk" "$f" >/dev/null)
  n=$((n + 1))
done < <(cd "$tmp/in" && find . -type f \( -name 'classes*.dex' -o -path './lib/*' \) | sed 's|^\./||' | sort)
[ "$n" -gt 0 ] || echo "finish-apk: warning: $in has no classes.dex or lib/ (not a cargo-quad-apk APK?)" >&2
"$aapt" list -v "$tmp/app.apk" | grep -E ' Stored .* assets/default\.sign$' >/dev/null \
  || die "assets/default.sign is not stored uncompressed"

# 3. Align (stored entries on 4-byte boundaries) and sign.
"$zipalign" -f -p 4 "$tmp/app.apk" "$tmp/aligned.apk"
if [ "$sign" = 1 ]; then
  apksigner="$(tool apksigner APKSIGNER)"
  ks="${KEYSTORE:-$HOME/.android/debug.keystore}"
  pass="${KS_PASS:-android}"; alias="${KS_ALIAS:-androiddebugkey}"
  if [ ! -f "$ks" ]; then
    command -v keytool >/dev/null 2>&1 || die "no keystore at $ks and no keytool to make one"
    mkdir -p "$(dirname "$ks")"
    keytool -genkeypair -keystore "$ks" -storepass "$pass" -keypass "$pass" -alias "$alias" \
      -keyalg RSA -keysize 2048 -validity 10000 -dname "CN=Android Debug,O=Android,C=US" >/dev/null 2>&1
  fi
  "$apksigner" sign --ks "$ks" --ks-pass "pass:$pass" --ks-key-alias "$alias" --out "$out" "$tmp/aligned.apk"
  "$apksigner" verify --min-sdk-version 26 "$out"
else
  cp "$tmp/aligned.apk" "$out"
fi
"$zipalign" -c -p 4 "$out" >/dev/null || die "$out: not aligned"
echo "finish-apk: wrote $out"
