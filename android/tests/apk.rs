//! The manifest and packaging, checked with Debian's Android tools (aapt, zipalign, apksigner):
//! an APK is packaged from the cargo-quad-apk style manifest and `assets/`, finished by
//! `finish-apk.sh` (reference manifest, stored dictionary, align, sign) and inspected with
//! `aapt dump badging` / `xmltree` / `list -v`. There is no NDK here, so the APK has no
//! classes.dex and no native library: this checks what packaging decides (package, SDK levels,
//! permissions, GLES requirement, receiver, asset storage, alignment, signature), not that the
//! app runs. Prints "skipped: …" when aapt or a platform jar is missing (CI installs them).

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(p: &str) -> String {
    std::fs::read_to_string(root().join(p)).unwrap_or_else(|e| panic!("{p}: {e}"))
}

fn found(tool: &str) -> bool {
    Command::new("sh")
        .arg("-c")
        .arg(format!("command -v {tool}"))
        .output()
        .is_ok_and(|o| o.status.success())
}

fn run(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap_or_else(|e| panic!("{cmd:?}: {e}"));
    assert!(
        out.status.success(),
        "{cmd:?} failed:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn platform_jar() -> Option<PathBuf> {
    if let Some(j) = std::env::var_os("ANDROID_JAR") {
        return Some(j.into());
    }
    let debian = Path::new("/usr/share/android-framework-res/framework-res.apk");
    debian.exists().then(|| debian.to_path_buf())
}

/// The `[package.metadata.android]` table and the reference manifest say the same things.
#[test]
fn cargo_metadata_agrees_with_the_manifest() {
    let toml = read("Cargo.toml");
    let xml = read("AndroidManifest.xml");
    let meta = &toml[toml
        .find("[package.metadata.android]")
        .expect("metadata table")..];
    let value = |key: &str| -> String {
        let line = meta
            .lines()
            .find(|l| l.starts_with(&format!("{key} =")))
            .unwrap_or_else(|| panic!("metadata {key}"));
        line.split('=')
            .nth(1)
            .unwrap()
            .trim()
            .trim_matches('"')
            .to_string()
    };
    assert!(xml.contains(&format!("package=\"{}\"", value("package_name"))));
    assert!(xml.contains(&format!(
        "android:minSdkVersion=\"{}\"",
        value("min_sdk_version")
    )));
    assert!(xml.contains(&format!(
        "android:targetSdkVersion=\"{}\"",
        value("target_sdk_version")
    )));
    assert_eq!(
        (
            value("opengles_version_major"),
            value("opengles_version_minor")
        ),
        ("2".to_string(), "0".to_string())
    );
    assert!(xml.contains("android:glEsVersion=\"0x00020000\""));
    // The library MainActivity loads is the last part of the package name: the binary's name.
    let lib = value("package_name")
        .rsplit('.')
        .next()
        .unwrap()
        .to_string();
    assert!(toml.contains(&format!("[[bin]]\nname = \"{lib}\"")));
    assert!(xml.contains(&format!("android:value=\"{lib}\"")));
    assert!(read("java/org/signrt/sms/SmsReceiver.java").contains(&format!("LIBRARY = \"{lib}\"")));
    // Same permissions, and none for the network.
    let perms = |s: &str, pat: &str| -> Vec<String> {
        let mut v: Vec<String> = s
            .match_indices(pat)
            .map(|(i, _)| {
                let rest = &s[i + pat.len()..];
                rest[..rest.find('"').unwrap()].to_string()
            })
            .collect();
        v.sort();
        v
    };
    let in_toml = perms(meta, "\nname = \"");
    let in_xml = perms(&xml, "<uses-permission android:name=\"");
    assert_eq!(in_toml, in_xml);
    assert!(in_xml.contains(&"android.permission.RECEIVE_SMS".to_string()));
    for p in in_xml {
        assert!(
            !p.contains("INTERNET") && !p.contains("NETWORK") && !p.contains("WIFI"),
            "network permission {p}"
        );
    }
}

/// quad.toml names files that exist, and the MainActivity inject has balanced sections.
#[test]
fn quad_toml_and_inject_are_well_formed() {
    let q = read("quad.toml");
    let files: Vec<&str> = q
        .lines()
        .filter_map(|l| l.trim().strip_prefix('"'))
        .map(|l| l.trim_end_matches(',').trim_end_matches('"'))
        .collect();
    assert_eq!(files.len(), 4, "{files:?}");
    for f in files.iter().chain(["java/MainActivityInject.java"].iter()) {
        assert!(root().join(f).exists(), "{f} listed but missing");
    }
    let inject = read("java/MainActivityInject.java");
    let mut open = None;
    for l in inject.lines().filter(|l| l.starts_with("//%")) {
        match (l.contains("END"), open) {
            (false, None) => open = Some(l),
            (true, Some(_)) => open = None,
            _ => panic!("unbalanced inject section at {l:?}"),
        }
    }
    assert!(open.is_none());
    for section in ["IMPORTS", "MAIN_ACTIVITY_BODY", "MAIN_ACTIVITY_ON_CREATE"] {
        assert!(inject.contains(&format!("//% {section}")), "{section}");
    }
}

#[test]
fn packaged_apk_has_the_receiver_permissions_gles_and_a_stored_dictionary() {
    for t in ["aapt", "zipalign"] {
        if !found(t) {
            println!("skipped: {t} not found (CI installs it from .ci/apt-packages.txt)");
            return;
        }
    }
    let Some(jar) = platform_jar() else {
        println!(
            "skipped: no platform jar (set ANDROID_JAR, or apt-get install android-framework-res)"
        );
        return;
    };
    let dir = std::env::temp_dir().join(format!("signrt-apk-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();

    // What cargo-quad-apk's aapt step makes: its generated manifest (no <receiver>) and assets.
    let generated = r#"<?xml version="1.0" encoding="utf-8"?>
<manifest xmlns:android="http://schemas.android.com/apk/res/android"
        package="org.signrt.player" android:versionCode="1" android:versionName="0.1.0">
    <uses-sdk android:targetSdkVersion="33" android:minSdkVersion="26" />
    <uses-feature android:glEsVersion="0x00020000" android:required="true"></uses-feature>
    <uses-permission android:name="android.permission.RECEIVE_SMS" />
    <uses-permission android:name="android.permission.POST_NOTIFICATIONS" />
    <application android:hasCode="true" android:label="signrt">
        <activity android:name=".MainActivity" android:label="signrt">
            <intent-filter>
                <action android:name="android.intent.action.MAIN" />
                <category android:name="android.intent.category.LAUNCHER" />
            </intent-filter>
        </activity>
    </application>
</manifest>"#;
    std::fs::create_dir_all(dir.join("gen")).unwrap();
    std::fs::write(dir.join("gen/AndroidManifest.xml"), generated).unwrap();
    let unsigned = dir.join("quad.apk");
    run(Command::new("aapt")
        .args(["package", "-f", "-M"])
        .arg(dir.join("gen/AndroidManifest.xml"))
        .arg("-I")
        .arg(&jar)
        .arg("-A")
        .arg(root().join("assets"))
        .arg("-F")
        .arg(&unsigned));

    // Placeholders (not code: there is no NDK or d8 here) to check that the script carries
    // cargo-quad-apk's dex and native libraries over unchanged.
    let carried = [
        ("classes.dex", b"placeholder dex".to_vec()),
        ("lib/arm64-v8a/libplayer.so", vec![7u8; 4096]),
    ];
    for (name, bytes) in &carried {
        let p = dir.join("carried").join(name);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(&p, bytes).unwrap();
        run(Command::new("aapt")
            .current_dir(dir.join("carried"))
            .arg("add")
            .arg(&unsigned)
            .arg(name));
    }
    let out = dir.join("signrt.apk");
    let sign = found("apksigner") && found("keytool");
    let mut finish = Command::new("bash");
    finish
        .arg(root().join("finish-apk.sh"))
        .arg(&unsigned)
        .arg(&out)
        .env("ANDROID_JAR", &jar)
        .env("KEYSTORE", dir.join("test.keystore"));
    if !sign {
        println!("note: apksigner/keytool missing: the APK is checked unsigned");
        finish.arg("--no-sign");
    }
    println!("{}", run(&mut finish));

    let badging = run(Command::new("aapt").args(["dump", "badging"]).arg(&out));
    println!("{badging}");
    assert!(badging.contains("package: name='org.signrt.player'"));
    assert!(badging.contains("sdkVersion:'26'"));
    assert!(badging.contains("targetSdkVersion:'33'"));
    assert!(badging.contains("uses-permission: name='android.permission.RECEIVE_SMS'"));
    assert!(badging.contains("uses-gl-es: '0x20000'"));
    assert!(badging.contains("launchable-activity: name='org.signrt.player.MainActivity'"));
    for l in badging.lines().filter(|l| l.starts_with("uses-permission")) {
        assert!(
            !l.contains("INTERNET") && !l.contains("NETWORK"),
            "network permission: {l}"
        );
    }

    let tree = run(Command::new("aapt")
        .args(["dump", "xmltree"])
        .arg(&out)
        .arg("AndroidManifest.xml"));
    let receiver = tree
        .find("E: receiver")
        .map(|i| &tree[i..])
        .expect("the finished APK declares the SMS receiver");
    assert!(receiver.contains("\"org.signrt.sms.SmsReceiver\""));
    assert!(receiver.contains("\"android.permission.BROADCAST_SMS\""));
    assert!(receiver.contains("\"android.provider.Telephony.SMS_RECEIVED\""));

    let list = run(Command::new("aapt").args(["list", "-v"]).arg(&out));
    let dict_len = std::fs::metadata(root().join("assets/default.sign"))
        .unwrap()
        .len();
    let line = list
        .lines()
        .find(|l| l.ends_with("assets/default.sign"))
        .expect("assets/default.sign in the APK");
    let cols: Vec<&str> = line.split_whitespace().collect();
    assert_eq!(
        cols[0],
        dict_len.to_string(),
        "the whole dictionary: {line}"
    );
    assert_eq!(cols[1], "Stored", "read in place needs it stored: {line}");
    for (name, bytes) in &carried {
        let l = list
            .lines()
            .find(|l| l.ends_with(name))
            .unwrap_or_else(|| panic!("{name} not carried over:\n{list}"));
        assert!(l.starts_with(&format!("{:>8}", bytes.len())), "{l}");
    }
    assert!(
        !list.contains("Generated"),
        "no trace of the generated manifest"
    );
    run(Command::new("zipalign").args(["-c", "-p", "4"]).arg(&out));
    if sign {
        run(Command::new("apksigner")
            .args(["verify", "--min-sdk-version", "26"])
            .arg(&out));
    }
    let _ = std::fs::remove_dir_all(&dir);
}
