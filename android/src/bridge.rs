//! JNI functions behind `org.signrt.sms.SmsBridge` (android/java/org/signrt/sms/SmsBridge.java):
//! the SMS receiver hands over the PDUs of a broadcast, the notification tap asks for a message
//! to be signed at once. They run on Android's UI thread and only touch the inbox. And behind
//! `org.signrt.bench.BenchBridge`: the launching intent asks for the bench mode.
//!
//! Errors never cross JNI as panics: bad arguments throw `IllegalArgumentException` in Java and
//! the function returns null / 0 / false.

use jni::objects::{JClass, JLongArray, JObjectArray, JString};
use jni::sys::{jboolean, jint, jlong, jlongArray, jstring, JNI_FALSE, JNI_TRUE};
use jni::JNIEnv;

use crate::bench::{self, BenchRequest};
use crate::inbox::{Delivery, SmsPart};
use crate::shared::with_inbox;

/// Status codes of `nativeDeliver`'s (status, id) pairs; the same constants as in Java.
pub const EMPTY: jlong = 0;
pub const QUEUED: jlong = 1;
pub const OVERFLOW: jlong = 2;
pub const TOO_LONG: jlong = 3;

/// Most PDUs one call accepts (a broadcast carries one message of at most 255 parts).
pub const MAX_CALL_PARTS: usize = 1024;

fn throw(env: &mut JNIEnv, msg: &str) {
    // If throwing fails a Java exception is already pending, which is what we want anyway.
    let _ = env.throw_new("java/lang/IllegalArgumentException", msg);
}

fn string_at(env: &mut JNIEnv, arr: &JObjectArray, i: i32, what: &str) -> Result<String, String> {
    let o = env
        .get_object_array_element(arr, i)
        .map_err(|e| format!("{what}[{i}]: {e}"))?;
    if o.is_null() {
        return Err(format!("{what}[{i}] is null"));
    }
    let s = JString::from(o);
    let v: String = env
        .get_string(&s)
        .map_err(|e| format!("{what}[{i}]: {e}"))?
        .into();
    let _ = env.delete_local_ref(s);
    Ok(v)
}

fn optional_string(env: &mut JNIEnv, s: &JString) -> Result<String, String> {
    if s.is_null() {
        return Ok(String::new());
    }
    Ok(env.get_string(s).map_err(|e| e.to_string())?.into())
}

fn deliver(
    env: &mut JNIEnv,
    senders: &JObjectArray,
    bodies: &JObjectArray,
    stamps: &JLongArray,
) -> Result<Vec<jlong>, String> {
    if senders.is_null() || bodies.is_null() || stamps.is_null() {
        return Err("senders, bodies and timestamps must not be null".into());
    }
    let n = env.get_array_length(senders).map_err(|e| e.to_string())?;
    let nb = env.get_array_length(bodies).map_err(|e| e.to_string())?;
    let nt = env.get_array_length(stamps).map_err(|e| e.to_string())?;
    if n != nb || n != nt {
        return Err(format!(
            "parallel arrays differ in length: {n} senders, {nb} bodies, {nt} timestamps"
        ));
    }
    if n as usize > MAX_CALL_PARTS {
        return Err(format!("{n} parts in one call (at most {MAX_CALL_PARTS})"));
    }
    let mut ts = vec![0 as jlong; n as usize];
    env.get_long_array_region(stamps, 0, &mut ts)
        .map_err(|e| e.to_string())?;
    let mut owned = Vec::with_capacity(n as usize);
    for i in 0..n {
        let s = string_at(env, senders, i, "senders")?;
        let b = string_at(env, bodies, i, "bodies")?;
        owned.push((s, b));
    }
    let parts: Vec<SmsPart> = owned
        .iter()
        .zip(&ts)
        .map(|((s, b), &t)| SmsPart {
            sender: s,
            body: b,
            timestamp_ms: t,
        })
        .collect();
    let out = with_inbox(|inbox| inbox.deliver(&parts));
    Ok(out
        .iter()
        .flat_map(|d| match *d {
            Delivery::Queued { id } => [QUEUED, id as jlong],
            Delivery::Overflow { id } => [OVERFLOW, id as jlong],
            Delivery::Empty => [EMPTY, 0],
            Delivery::TooLong { .. } => [TOO_LONG, 0],
        })
        .collect())
}

/// `static native long[] nativeDeliver(String[] senders, String[] bodies, long[] timestampsMs)`
#[no_mangle]
pub extern "system" fn Java_org_signrt_sms_SmsBridge_nativeDeliver<'l>(
    mut env: JNIEnv<'l>,
    _class: JClass<'l>,
    senders: JObjectArray<'l>,
    bodies: JObjectArray<'l>,
    stamps: JLongArray<'l>,
) -> jlongArray {
    let result = deliver(&mut env, &senders, &bodies, &stamps).and_then(|codes| {
        let arr = env
            .new_long_array(codes.len() as i32)
            .map_err(|e| e.to_string())?;
        env.set_long_array_region(&arr, 0, &codes)
            .map_err(|e| e.to_string())?;
        Ok(arr.into_raw())
    });
    match result {
        Ok(a) => a,
        Err(e) => {
            throw(&mut env, &format!("SmsBridge.deliver: {e}"));
            std::ptr::null_mut()
        }
    }
}

fn message_field(env: &mut JNIEnv, id: jlong, sender: bool) -> jstring {
    let v = with_inbox(|inbox| {
        inbox.message(id as u64).map(|m| {
            if sender {
                m.sender.clone()
            } else {
                m.text.clone()
            }
        })
    });
    match v.map(|s| env.new_string(s)) {
        Some(Ok(s)) => s.into_raw(),
        _ => std::ptr::null_mut(),
    }
}

/// `static native String nativeText(long id)`: null if the id is unknown.
#[no_mangle]
pub extern "system" fn Java_org_signrt_sms_SmsBridge_nativeText<'l>(
    mut env: JNIEnv<'l>,
    _class: JClass<'l>,
    id: jlong,
) -> jstring {
    message_field(&mut env, id, false)
}

/// `static native String nativeSender(long id)`: null if the id is unknown.
#[no_mangle]
pub extern "system" fn Java_org_signrt_sms_SmsBridge_nativeSender<'l>(
    mut env: JNIEnv<'l>,
    _class: JClass<'l>,
    id: jlong,
) -> jstring {
    message_field(&mut env, id, true)
}

/// `static native boolean nativeOpen(long id, String sender, String text)`
#[no_mangle]
pub extern "system" fn Java_org_signrt_sms_SmsBridge_nativeOpen<'l>(
    mut env: JNIEnv<'l>,
    _class: JClass<'l>,
    id: jlong,
    sender: JString<'l>,
    text: JString<'l>,
) -> jboolean {
    let args = optional_string(&mut env, &sender)
        .and_then(|s| optional_string(&mut env, &text).map(|t| (s, t)));
    match args {
        Ok((s, t)) => {
            if with_inbox(|inbox| inbox.request_play_now(id as u64, &s, &t)) {
                JNI_TRUE
            } else {
                JNI_FALSE
            }
        }
        Err(e) => {
            throw(&mut env, &format!("SmsBridge.open: {e}"));
            JNI_FALSE
        }
    }
}

/// `static native int nativePending()`
#[no_mangle]
pub extern "system" fn Java_org_signrt_sms_SmsBridge_nativePending<'l>(
    _env: JNIEnv<'l>,
    _class: JClass<'l>,
) -> jint {
    with_inbox(|inbox| inbox.pending() as jint)
}

/// `static native boolean nativeRequest(int frames, String filesDir)`: queue the bench mode
/// (see [`crate::bench`]); `filesDir` may be null (the JSON then goes to logcat only).
#[no_mangle]
pub extern "system" fn Java_org_signrt_bench_BenchBridge_nativeRequest<'l>(
    mut env: JNIEnv<'l>,
    _class: JClass<'l>,
    frames: jint,
    files_dir: JString<'l>,
) -> jboolean {
    match optional_string(&mut env, &files_dir) {
        Ok(dir) => {
            bench::request(BenchRequest::from_intent(frames, Some(&dir)));
            JNI_TRUE
        }
        Err(e) => {
            throw(&mut env, &format!("BenchBridge.onIntent: {e}"));
            JNI_FALSE
        }
    }
}
