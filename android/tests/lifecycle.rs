//! Activity life cycle against the process-wide state, the way the stage drives it on Android:
//! several GL contexts one after the other (activity destroyed and recreated), surface loss
//! and pause/resume in between, SMS arriving throughout. The dictionary is opened once, the
//! queue keeps every message in order, and each context gets its own GL generation.

use signrt_android::app::dictionary_opens;
use signrt_android::inbox::{Delivery, SmsPart};
use signrt_android::shared::{update, with_app, with_inbox};

static DICT: &[u8] = include_bytes!("../../assets/default.sign");

fn dictionary() -> Result<&'static [u8], String> {
    Ok(DICT)
}

fn never() -> Result<&'static [u8], String> {
    Err("the dictionary must not be opened again".into())
}

fn sms(body: &str) {
    let d = with_inbox(|i| {
        i.deliver(&[SmsPart {
            sender: "+1",
            body,
            timestamp_ms: 0,
        }])
    });
    assert!(matches!(d[0], Delivery::Queued { .. }), "{d:?}");
}

#[test]
fn contexts_come_and_go_the_dictionary_and_queue_stay() {
    assert_eq!(dictionary_opens(), 0);
    // A message arrives before any activity exists (the receiver started the process).
    sms("你好");
    let mut seen: Vec<String> = Vec::new();
    let frame = |dt: f32, seen: &mut Vec<String>| {
        with_app(never, |app| {
            update(app, dt);
            if let Some(c) = app.kiosk.current() {
                if seen.last().map(String::as_str) != Some(c) {
                    seen.push(c.to_string());
                }
            }
        })
        .expect("state is there");
    };
    for generation in 1..=3u32 {
        // miniquad start: a new Stage attaches to the state (first time: opens it).
        let opener = if generation == 1 { dictionary } else { never };
        let g = with_app(opener, |app| app.attach_gl()).expect("open");
        assert_eq!(g, generation);
        assert_eq!(dictionary_opens(), 1, "opened once per process");
        for _ in 0..30 {
            frame(1.0 / 30.0, &mut seen);
        }
        // Home button: pause; the surface goes; SMS keep arriving; update runs without draw.
        with_app(never, |app| app.on_pause()).unwrap();
        let t = with_app(never, |app| app.kiosk.time()).unwrap();
        sms(&format!("消息{generation}"));
        for _ in 0..60 {
            frame(1.0 / 30.0, &mut seen);
        }
        assert_eq!(with_app(never, |app| app.kiosk.time()).unwrap(), t);
        with_app(never, |app| app.on_resume()).unwrap();
        for _ in 0..30 {
            frame(1.0 / 30.0, &mut seen);
        }
        // Then the activity is destroyed: the Stage and its GL context go, the state stays.
    }
    for _ in 0..(30 * 60) {
        frame(1.0 / 30.0, &mut seen);
    }
    assert_eq!(
        seen,
        ["你好", "消息1", "消息2", "消息3"],
        "in order, none dropped"
    );
    assert_eq!(dictionary_opens(), 1);
    assert_eq!(with_app(never, |app| app.gl_contexts()).unwrap(), 3);
    assert_eq!(with_inbox(|i| i.pending()), 0);
}
