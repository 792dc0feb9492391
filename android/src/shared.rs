//! Process-wide state: the inbox (written by the SMS receiver on Android's UI thread) and the
//! app (dictionary, player, queue; used by the render thread). Both outlive any activity, GL
//! context or surface: when Android destroys the activity and creates it again (or the
//! receiver started the process with no activity at all), the next miniquad start finds the
//! dictionary open and the queue as it was.

use std::sync::{Mutex, MutexGuard, PoisonError};
use std::time::{SystemTime, UNIX_EPOCH};

use crate::app::{App, Signer};
use crate::inbox::Inbox;

static INBOX: Mutex<Option<Inbox>> = Mutex::new(None);
static APP: Mutex<Option<App>> = Mutex::new(None);

fn lock<T>(m: &'static Mutex<T>) -> MutexGuard<'static, T> {
    // A panic elsewhere while holding the lock leaves the data as consistent as any frame
    // boundary: keep going rather than take the app down with it.
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

fn now_ms() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(1, |d| d.as_millis() as u64)
}

/// The process's inbox (created on first use; ids start at the wall clock in milliseconds).
pub fn with_inbox<R>(f: impl FnOnce(&mut Inbox) -> R) -> R {
    let mut g = lock(&INBOX);
    f(g.get_or_insert_with(|| Inbox::new(now_ms())))
}

/// The process's app, opening the dictionary from `bytes` the first time only.
pub fn with_app<R>(
    bytes: impl FnOnce() -> Result<&'static [u8], String>,
    f: impl FnOnce(&mut App) -> R,
) -> Result<R, String> {
    let mut g = lock(&APP);
    if g.is_none() {
        let signer = Signer::open(bytes()?).map_err(|e| e.to_string())?;
        *g = Some(App::new(signer));
    }
    match g.as_mut() {
        Some(app) => Ok(f(app)),
        None => Err("app state missing".into()),
    }
}

/// One frame's update: the app against the inbox (app lock, then inbox lock; the receiver
/// only ever takes the inbox lock, so the two cannot deadlock).
pub fn update(app: &mut App, dt: f32) {
    with_inbox(|inbox| app.update(dt, inbox));
}
