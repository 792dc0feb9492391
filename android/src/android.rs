//! Android only: the dictionary read in place from the APK, and the miniquad start.
//!
//! The default dictionary ships as the asset `assets/default.sign`. `AAssetManager_open` with
//! `AASSET_MODE_BUFFER` and `AAsset_getBuffer` give a pointer into the APK's memory-mapped
//! file when the entry is *stored* (not deflated) in the APK — no copy, no heap; the pages are
//! file-backed and the kernel can drop them under pressure. `android/finish-apk.sh` makes sure
//! the entry is stored (aapt deflates unknown extensions by default); if it is compressed after
//! all, Android inflates it into one heap buffer, and the log says so.
//! The asset is never closed: the archive borrows it for the life of the process.

use std::ffi::CStr;

use miniquad::native::android::{self as mq, ndk_sys};
use miniquad::window;

use crate::stage::{log, Failed, Stage};

const ASSET: &CStr = c"default.sign";

static DICTIONARY: std::sync::OnceLock<Result<&'static [u8], String>> = std::sync::OnceLock::new();

/// The dictionary's bytes, mapped from the APK on first call.
pub fn dictionary() -> Result<&'static [u8], String> {
    DICTIONARY.get_or_init(open_asset).clone()
}

fn open_asset() -> Result<&'static [u8], String> {
    // SAFETY: miniquad has set ACTIVITY (a global ref) and the VM before calling quad_main;
    // every JNI function pointer is checked before use.
    unsafe {
        let env = mq::attach_jni_env();
        let activity = mq::ACTIVITY;
        if env.is_null() || activity.is_null() {
            return Err("no activity to read assets from".into());
        }
        let jni = &**env;
        let (Some(get_class), Some(get_method), Some(call_object)) =
            (jni.GetObjectClass, jni.GetMethodID, jni.CallObjectMethod)
        else {
            return Err("JNI function table incomplete".into());
        };
        let class = get_class(env, activity);
        let mid = get_method(
            env,
            class,
            c"getAssets".as_ptr(),
            c"()Landroid/content/res/AssetManager;".as_ptr(),
        );
        if mid.is_null() {
            return Err("Activity.getAssets not found".into());
        }
        let java_mgr = call_object(env, activity, mid);
        let mgr = mq::AAssetManager_fromJava(env, java_mgr);
        if mgr.is_null() {
            return Err("no AAssetManager".into());
        }
        let asset =
            ndk_sys::AAssetManager_open(mgr, ASSET.as_ptr(), ndk_sys::AASSET_MODE_BUFFER as _);
        if asset.is_null() {
            return Err("asset default.sign is not in the APK (assets/default.sign)".into());
        }
        let len = ndk_sys::AAsset_getLength64(asset);
        let buf = ndk_sys::AAsset_getBuffer(asset) as *const u8;
        if buf.is_null() || len <= 0 {
            ndk_sys::AAsset_close(asset);
            return Err("asset default.sign could not be mapped".into());
        }
        if ndk_sys::AAsset_isAllocated(asset) != 0 {
            log(
                "default.sign is compressed in the APK: inflated into the heap \
                 (package it stored: android/finish-apk.sh)",
            );
        } else {
            log(&format!(
                "default.sign mapped in place from the APK ({len} bytes)"
            ));
        }
        // Deliberately not closed: the slice lives as long as the process.
        Ok(std::slice::from_raw_parts(buf, len as usize))
    }
}

/// Full screen player; see [`crate::stage`].
pub fn run() {
    let conf = miniquad::conf::Conf {
        window_title: "signrt".to_string(),
        fullscreen: true,
        high_dpi: true,
        sample_count: 4,
        ..Default::default()
    };
    miniquad::start(conf, || {
        let ctx = window::new_rendering_backend();
        // The Stage takes the context by value; a failed start needs a second one for the
        // error screen, which miniquad hands out as often as asked.
        match Stage::new(ctx, dictionary) {
            Ok(s) => Box::new(s),
            Err(e) => {
                log(&format!("cannot start: {e}"));
                Box::new(Failed {
                    ctx: window::new_rendering_backend(),
                })
            }
        }
    });
}
