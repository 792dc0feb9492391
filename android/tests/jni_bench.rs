//! The bench mode's JNI bridge against a real JVM: the shipped `BenchBridge.java` compiled with
//! javac, OpenJDK started in this process, the Rust function bound with RegisterNatives, and
//! `BenchBridge.onIntent` called with the extras `am start --ez bench true --ei frames N` gives:
//! the request reaches the stage's queue with its frames and folder. (The intent itself is read
//! in MainActivityInject.java, which needs android.jar; see docs/phones.md.)
//! Prints "skipped: no JVM" when no JDK is installed (CI installs default-jdk-headless).

mod common;

use std::path::Path;
use std::process::Command;

use common::which;
use jni::objects::{JObject, JValue};
use jni::{InitArgsBuilder, JNIVersion, JavaVM, NativeMethod};
use signrt::bench::profile::PHONE_FRAMES;
use signrt_android::bench::{take_request, BenchRequest};
use signrt_android::bridge::Java_org_signrt_bench_BenchBridge_nativeRequest;

const DRIVER: &str = r#"
import org.signrt.bench.BenchBridge;

public class BenchDriver {
    public static boolean intent(boolean bench, int frames, String dir) {
        return BenchBridge.onIntent(bench, frames, dir);
    }
    public static String extras() {
        return BenchBridge.EXTRA_BENCH + " " + BenchBridge.EXTRA_FRAMES;
    }
}
"#;

fn on_intent(env: &mut jni::JNIEnv, bench: bool, frames: i32, dir: Option<&str>) -> bool {
    let dir = match dir {
        Some(d) => JObject::from(env.new_string(d).expect("string")),
        None => JObject::null(),
    };
    env.call_static_method(
        "BenchDriver",
        "intent",
        "(ZILjava/lang/String;)Z",
        &[
            JValue::Bool(bench as u8),
            JValue::Int(frames),
            JValue::Object(&dir),
        ],
    )
    .and_then(|v| v.z())
    .expect("BenchBridge.onIntent")
}

#[test]
fn bench_intent_reaches_the_stage_through_a_real_jvm() {
    let (Some(javac), Some(_java)) = (which("javac"), which("java")) else {
        println!("skipped: no JVM (javac/java not found; CI installs default-jdk-headless)");
        return;
    };
    let dir = std::env::temp_dir().join(format!("signrt-jni-bench-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let driver = dir.join("BenchDriver.java");
    std::fs::write(&driver, DRIVER).unwrap();
    let bridge =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("java/org/signrt/bench/BenchBridge.java");
    let out = Command::new(&javac)
        .args(["-encoding", "UTF-8", "-d"])
        .arg(&dir)
        .arg(&bridge)
        .arg(&driver)
        .output()
        .expect("run javac");
    assert!(
        out.status.success(),
        "javac failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let args = InitArgsBuilder::new()
        .version(JNIVersion::V8)
        .option(format!("-Djava.class.path={}", dir.display()))
        .option("-Xcheck:jni")
        .build()
        .expect("JVM args");
    let jvm = JavaVM::new(args).unwrap_or_else(|e| {
        panic!(
            "a JDK is installed ({}) but the JVM did not start: {e}",
            javac.display()
        )
    });
    let mut guard = jvm.attach_current_thread().expect("attach");
    let env = &mut *guard;
    let natives = vec![NativeMethod {
        name: "nativeRequest".into(),
        sig: "(ILjava/lang/String;)Z".into(),
        fn_ptr: Java_org_signrt_bench_BenchBridge_nativeRequest as *mut _,
    }];
    env.register_native_methods("org/signrt/bench/BenchBridge", &natives)
        .expect("RegisterNatives: the Java declaration matches the Rust function");

    // The extras' names are the ones docs/phones.md's adb command uses.
    let extras = env
        .call_static_method("BenchDriver", "extras", "()Ljava/lang/String;", &[])
        .and_then(|v| v.l())
        .expect("extras");
    let extras: String = env.get_string(&extras.into()).expect("string").into();
    assert_eq!(extras, "bench frames");

    // An intent without `--ez bench true` asks for nothing.
    assert!(!on_intent(env, false, 90, Some("/x")));
    assert_eq!(take_request(), None);
    // `--ez bench true --ei frames 90`, files folder given.
    assert!(on_intent(
        env,
        true,
        90,
        Some("/sdcard/Android/data/org.signrt.player/files")
    ));
    assert_eq!(
        take_request(),
        Some(BenchRequest {
            frames: 90,
            out_dir: Some("/sdcard/Android/data/org.signrt.player/files".into()),
        })
    );
    assert_eq!(take_request(), None, "taken once");
    // No frames extra (getIntExtra gives 0) and no folder: the phone default, logcat only.
    assert!(on_intent(env, true, 0, None));
    assert_eq!(
        take_request(),
        Some(BenchRequest {
            frames: PHONE_FRAMES,
            out_dir: None,
        })
    );
    let _ = std::fs::remove_dir_all(&dir);
}
