//! The phone app around the runtime (see the android issue).
