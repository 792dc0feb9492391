//! What one bench run measures: the picture sizes, which loops (with or without the MSAA ones),
//! how frames are paced, and whether the process runs on one core. GL-free.

use super::{Run, RUNS};

/// The size every profile measures first: the top-level JSON fields (`width`, `height`,
/// `headless_fps`, `runs`) are for it, so figures from any device compare.
pub const REFERENCE_SIZE: (u32, u32) = (480, 800);

/// A phone's display refresh: frames are presented on 60 Hz vsync ticks.
pub const PHONE_VSYNC_HZ: f64 = 60.0;

/// Frames per loop on the phone (paced at 60 Hz: a loop of 180 frames takes 3 s).
pub const PHONE_FRAMES: usize = 180;

/// Frames per loop when none is asked for on the desktop.
pub const DESKTOP_FRAMES: usize = 300;

/// How frames follow one another in a timed loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pacing {
    /// Each frame starts as soon as the last one finished: throughput.
    Unpaced,
    /// Each frame starts on a tick of a `hz` clock, as a phone's frames start on vsync; a frame
    /// that takes longer than one tick misses the next one (counted) and the loop waits for the
    /// tick after.
    Vsync { hz: f64 },
}

impl Pacing {
    pub fn hz(&self) -> Option<f64> {
        match *self {
            Pacing::Unpaced => None,
            Pacing::Vsync { hz } => Some(hz),
        }
    }
}

/// The named profiles (`--profile`; the phone app uses [`ProfileName::Phone`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProfileName {
    /// Desktop default: 480×800, with and without 4× MSAA, unpaced, on the cores it is given.
    Default,
    /// A phone-like desktop run: one core, 480×800, no MSAA, frames paced at 60 Hz.
    LowEnd,
    /// The phone app's bench mode: 480×800 and the screen's size, MSAA loops, paced at 60 Hz.
    Phone,
}

impl ProfileName {
    pub fn as_str(&self) -> &'static str {
        match self {
            ProfileName::Default => "default",
            ProfileName::LowEnd => "low-end",
            ProfileName::Phone => "phone",
        }
    }
}

/// What one bench run measures.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    pub name: ProfileName,
    /// Picture sizes, each measured with every loop; the first is [`REFERENCE_SIZE`].
    pub sizes: Vec<(u32, u32)>,
    /// Include the 4× MSAA loops.
    pub msaa: bool,
    pub pacing: Pacing,
    /// Frames per loop (split over the rounds).
    pub frames: usize,
    /// Run on one CPU core (the desktop front end pins the process before the GL context
    /// exists, so the driver's threads share that core too).
    pub one_core: bool,
    /// How much the avatar's mouth says (`--mouthing`): full by default.
    pub mouthing: crate::mouthing::MouthingMode,
}

impl Profile {
    /// `signrt bench` (no `--profile`).
    pub fn desktop(frames: usize) -> Profile {
        Profile {
            name: ProfileName::Default,
            sizes: vec![REFERENCE_SIZE],
            msaa: true,
            pacing: Pacing::Unpaced,
            frames,
            one_core: false,
            mouthing: Default::default(),
        }
    }

    /// `signrt bench --profile low-end`: what a low-end phone gives, on a desktop.
    pub fn low_end(frames: usize) -> Profile {
        Profile {
            name: ProfileName::LowEnd,
            sizes: vec![REFERENCE_SIZE],
            msaa: false,
            pacing: Pacing::Vsync { hz: PHONE_VSYNC_HZ },
            frames,
            one_core: true,
            mouthing: Default::default(),
        }
    }

    /// The phone app's bench: 480×800 first, then the screen (`screen`, physical pixels) unless
    /// it is the same size.
    pub fn phone(screen: (u32, u32), frames: usize) -> Profile {
        let mut p = Profile {
            name: ProfileName::Phone,
            sizes: vec![REFERENCE_SIZE],
            msaa: true,
            pacing: Pacing::Vsync { hz: PHONE_VSYNC_HZ },
            frames,
            one_core: false,
            mouthing: Default::default(),
        };
        p.add_size(screen);
        p
    }

    /// Measure `size` too (after those already listed; a repeat or an empty size is ignored).
    pub fn add_size(&mut self, size: (u32, u32)) {
        if size.0 > 0 && size.1 > 0 && !self.sizes.contains(&size) {
            self.sizes.push(size);
        }
    }

    /// The loops this profile runs, in order.
    pub fn runs(&self) -> impl Iterator<Item = &'static Run> + '_ {
        RUNS.iter().filter(|r| self.msaa || r.samples == 1)
    }
}

/// Vsync-style frame pacing on a clock in seconds: frame `k` starts on a tick; after it, the loop
/// sleeps until the first tick after the work ended (at least the next one).
#[derive(Clone, Debug)]
pub struct Pacer {
    interval: f64,
    start: f64,
    tick: u64,
    missed: u64,
}

impl Pacer {
    /// A pacer at `hz` whose tick 0 is `start`.
    pub fn new(hz: f64, start: f64) -> Pacer {
        Pacer {
            interval: 1.0 / hz.max(1e-3),
            start,
            tick: 0,
            missed: 0,
        }
    }

    /// A frame's work ended at `now`: how long to sleep until the next frame's tick.
    pub fn after_frame(&mut self, now: f64) -> f64 {
        let since = ((now - self.start) / self.interval).max(0.0);
        // The first tick at or after `now` (a frame ending exactly on a tick makes it).
        let next = (since - 1e-9).ceil().max(0.0) as u64;
        let next = next.max(self.tick + 1);
        self.missed += next - (self.tick + 1);
        self.tick = next;
        (self.start + next as f64 * self.interval - now).max(0.0)
    }

    /// Ticks that passed with no new frame because one took too long.
    pub fn missed(&self) -> u64 {
        self.missed
    }

    /// Ticks since the start, i.e. the paced loop's length in intervals.
    pub fn ticks(&self) -> u64 {
        self.tick
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pacer_waits_for_the_next_tick_and_counts_missed_ones() {
        let mut p = Pacer::new(60.0, 10.0);
        let i = 1.0 / 60.0;
        // A 5 ms frame: sleep the rest of the interval.
        let s = p.after_frame(10.0 + 0.005);
        assert!((s - (i - 0.005)).abs() < 1e-9, "{s}");
        assert_eq!((p.ticks(), p.missed()), (1, 0));
        // The next frame takes 2.5 intervals: it misses two ticks and waits for the third.
        let s = p.after_frame(10.0 + i * 3.5);
        assert!((s - i * 0.5).abs() < 1e-9, "{s}");
        assert_eq!((p.ticks(), p.missed()), (4, 2));
        // Ending exactly on a tick: that tick starts the next frame, no miss, no sleep.
        let s = p.after_frame(10.0 + i * 5.0);
        assert!(s.abs() < 1e-9, "{s}");
        assert_eq!(
            (p.ticks(), p.missed()),
            (5, 2),
            "the earlier misses stay counted"
        );
    }

    #[test]
    fn profiles_measure_the_reference_size_first() {
        let p = Profile::phone((1080, 2340), PHONE_FRAMES);
        assert_eq!(p.sizes, vec![REFERENCE_SIZE, (1080, 2340)]);
        assert_eq!(p.runs().count(), RUNS.len());
        // A phone whose screen is 480×800 is measured once.
        assert_eq!(
            Profile::phone(REFERENCE_SIZE, 10).sizes,
            vec![REFERENCE_SIZE]
        );
        let low = Profile::low_end(DESKTOP_FRAMES);
        assert!(low.one_core && low.pacing.hz() == Some(PHONE_VSYNC_HZ));
        assert!(low.runs().all(|r| r.samples == 1), "no MSAA loop");
        assert!(low.runs().any(|r| r.key == "render"), "the headline loop");
        assert_eq!(Profile::desktop(300).pacing, Pacing::Unpaced);
    }
}
