//! The JNI bridge against a real JVM: compiles the shipped `SmsBridge.java` and a driver with
//! javac, starts OpenJDK in this process (jni's `invocation` feature), binds the Rust functions
//! with RegisterNatives and calls the Java side the way the SMS receiver does.
//! Prints "skipped: no JVM" when no JDK is installed (CI installs default-jdk-headless).

mod common;

use std::path::Path;
use std::process::Command;

use common::which;

use jni::objects::{JObject, JString, JValue};
use jni::{InitArgsBuilder, JNIVersion, JavaVM, NativeMethod};
use signrt_android::bridge::*;
use signrt_android::shared::with_inbox;

const DRIVER: &str = r#"
import org.signrt.sms.SmsBridge;

public class BridgeDriver {
    static String show(SmsBridge.Delivery[] ds) {
        StringBuilder b = new StringBuilder();
        for (SmsBridge.Delivery d : ds) {
            if (b.length() > 0) b.append('|');
            b.append(d.status).append(':').append(d.sender).append(':').append(d.text);
        }
        return b.toString();
    }

    // One broadcast: a three-part message from one sender, then one from another.
    public static String multipart() {
        return show(SmsBridge.deliver(
            new String[] {"+4911", "+4911", "+4911", "+4922"},
            new String[] {"Meet me tomorr", "ow at the stat", "ion.", "\u4f60\u597d \ud83d\udc4b"},
            new long[] {5, 6, 7, 8}));
    }

    public static String blank() {
        return show(SmsBridge.deliver(new String[] {"+1"}, new String[] {" \r\n "}, new long[] {0}));
    }

    public static String mismatched() {
        try {
            SmsBridge.deliver(new String[] {"+1", "+1"}, new String[] {"a"}, new long[] {0, 0});
            return "no exception";
        } catch (IllegalArgumentException e) {
            return "IAE " + e.getMessage();
        }
    }

    public static String nullBody() {
        try {
            SmsBridge.deliver(new String[] {"+1"}, new String[] {null}, new long[] {0});
            return "no exception";
        } catch (IllegalArgumentException e) {
            return "IAE " + e.getMessage();
        }
    }

    public static String fill(int n) {
        int queued = 0, overflow = 0;
        for (int i = 0; i < n; i++) {
            SmsBridge.Delivery[] d = SmsBridge.deliver(
                new String[] {"+1"}, new String[] {"message " + i}, new long[] {i});
            if (d[0].status == SmsBridge.QUEUED) queued++;
            if (d[0].status == SmsBridge.OVERFLOW) overflow++;
        }
        return queued + " " + overflow + " " + SmsBridge.pending();
    }

    public static boolean open(long id, String sender, String text) {
        return SmsBridge.open(id, sender, text);
    }
}
"#;

fn call_string(env: &mut jni::JNIEnv, class: &str, name: &str, args: &[JValue]) -> String {
    let sig = match args.len() {
        0 => "()Ljava/lang/String;",
        _ => "(I)Ljava/lang/String;",
    };
    let v = env
        .call_static_method(class, name, sig, args)
        .and_then(|v| v.l())
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    let s = JString::from(v);
    env.get_string(&s).expect("string").into()
}

#[test]
fn sms_bridge_through_a_real_jvm() {
    let (Some(javac), Some(_java)) = (which("javac"), which("java")) else {
        println!("skipped: no JVM (javac/java not found; CI installs default-jdk-headless)");
        return;
    };
    let dir = std::env::temp_dir().join(format!("signrt-jni-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let driver = dir.join("BridgeDriver.java");
    std::fs::write(&driver, DRIVER).unwrap();
    let bridge = Path::new(env!("CARGO_MANIFEST_DIR")).join("java/org/signrt/sms/SmsBridge.java");
    let out = Command::new(&javac)
        .arg("-encoding")
        .arg("UTF-8")
        .arg("-d")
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
    let jvm = match JavaVM::new(args) {
        Ok(j) => j,
        Err(e) => panic!(
            "a JDK is installed ({}) but the JVM did not start: {e}",
            javac.display()
        ),
    };
    let mut guard = jvm.attach_current_thread().expect("attach");
    let env = &mut *guard;

    let natives = vec![
        NativeMethod {
            name: "nativeDeliver".into(),
            sig: "([Ljava/lang/String;[Ljava/lang/String;[J)[J".into(),
            fn_ptr: Java_org_signrt_sms_SmsBridge_nativeDeliver as *mut _,
        },
        NativeMethod {
            name: "nativeText".into(),
            sig: "(J)Ljava/lang/String;".into(),
            fn_ptr: Java_org_signrt_sms_SmsBridge_nativeText as *mut _,
        },
        NativeMethod {
            name: "nativeSender".into(),
            sig: "(J)Ljava/lang/String;".into(),
            fn_ptr: Java_org_signrt_sms_SmsBridge_nativeSender as *mut _,
        },
        NativeMethod {
            name: "nativeOpen".into(),
            sig: "(JLjava/lang/String;Ljava/lang/String;)Z".into(),
            fn_ptr: Java_org_signrt_sms_SmsBridge_nativeOpen as *mut _,
        },
        NativeMethod {
            name: "nativePending".into(),
            sig: "()I".into(),
            fn_ptr: Java_org_signrt_sms_SmsBridge_nativePending as *mut _,
        },
    ];
    env.register_native_methods("org/signrt/sms/SmsBridge", &natives)
        .expect("RegisterNatives: the Java declarations match the Rust functions");

    // Multi-part join, sender split, UTF-16 surrogate pair (emoji) through modified UTF-8.
    let r = call_string(env, "BridgeDriver", "multipart", &[]);
    assert_eq!(
        r, "1:+4911:Meet me tomorrow at the station.|1:+4922:你好 👋",
        "Java sees what Rust queued"
    );
    let first = with_inbox(|i| i.pop()).expect("queued in Rust");
    assert_eq!(first.text, "Meet me tomorrow at the station.");
    let second = with_inbox(|i| i.pop()).expect("second");
    assert_eq!(
        (second.sender.as_str(), second.text.as_str()),
        ("+4922", "你好 👋")
    );

    assert_eq!(
        call_string(env, "BridgeDriver", "blank", &[]),
        "0:null:null"
    );

    let r = call_string(env, "BridgeDriver", "mismatched", &[]);
    assert!(
        r.starts_with("IAE SmsBridge.deliver: parallel arrays differ"),
        "{r}"
    );
    let r = call_string(env, "BridgeDriver", "nullBody", &[]);
    assert_eq!(r, "IAE SmsBridge.deliver: bodies[0] is null");

    // Bounded queue: the overflow is reported to Java, the queue holds its bound.
    let max = signrt_android::inbox::MAX_PENDING as i32;
    let r = call_string(env, "BridgeDriver", "fill", &[JValue::Int(max + 3)]);
    assert_eq!(r, format!("{max} 3 {max}"));

    // A tapped notification for a message this process never saw (process restarted).
    let sender = env.new_string("+4933").unwrap();
    let text = env.new_string("  see you\nsoon ").unwrap();
    let ok = env
        .call_static_method(
            "BridgeDriver",
            "open",
            "(JLjava/lang/String;Ljava/lang/String;)Z",
            &[
                JValue::Long(42),
                JValue::Object(&JObject::from(sender)),
                JValue::Object(&JObject::from(text)),
            ],
        )
        .and_then(|v| v.z())
        .expect("open");
    assert!(ok);
    let m = with_inbox(|i| i.take_play_now()).expect("play-now request reached Rust");
    assert_eq!(
        (m.id, m.sender.as_str(), m.text.as_str()),
        (42, "+4933", "see you soon")
    );
    let _ = std::fs::remove_dir_all(&dir);
}
