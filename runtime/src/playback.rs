//! The kiosk on the signer, without GL: each frame, what `signrt play`'s window does before it
//! draws — time moves on (the queue's and the avatar's own clock), a message the kiosk starts is
//! planned, and the pose, face and subtitle line are made at the kiosk's time. The window draws
//! the result; `signrt play --simulate` runs the same frames on a simulated clock and draws
//! nothing (the soak test: thousands of messages, memory sampled, every one played in order).

use std::ops::Range;

use crate::face::FaceWeights;
use crate::kiosk::Kiosk;
use crate::plan::Plan;
use crate::signer::{Signer, SignerError};
use crate::skeleton::Transform;
use crate::subtitle::subtitle_line_marked;
use crate::text::TextPlan;

/// What a frame's update started.
#[derive(Debug)]
pub enum Started {
    /// A message, planned: `duration` seconds at the kiosk's speed.
    Message { text: String, duration: f32 },
    /// A message that cannot be signed: skipped (the kiosk stays up), with why.
    Failed { text: String, error: SignerError },
}

/// The kiosk's queue and state, the signer, and the plan of the message playing.
pub struct KioskPlayback<'a> {
    pub kiosk: Kiosk,
    pub signer: Signer<'a>,
    /// The message playing (or last played); `None` before the first and after a failed one.
    pub plan: Option<TextPlan>,
    empty: Plan,
}

impl<'a> KioskPlayback<'a> {
    pub fn new(signer: Signer<'a>, kiosk: Kiosk) -> KioskPlayback<'a> {
        KioskPlayback {
            kiosk,
            signer,
            plan: None,
            empty: Plan::empty(),
        }
    }

    /// Moves time on by `dt` seconds: the kiosk's (not while paused or between messages) and
    /// the avatar's clock (always: life goes on); plans a message the kiosk starts.
    pub fn update(&mut self, dt: f32) -> Option<Started> {
        self.kiosk.advance(dt);
        self.signer.advance_clock(dt);
        let req = self.kiosk.plan_request()?;
        match self.signer.plan_glossed(&req.text, req.speed) {
            Ok(p) => {
                let duration = p.plan.duration;
                self.kiosk.planned(duration);
                self.plan = Some(p);
                Some(Started::Message {
                    text: req.text,
                    duration,
                })
            }
            Err(error) => {
                self.plan = None;
                self.kiosk.planned(0.0);
                Some(Started::Failed {
                    text: req.text,
                    error,
                })
            }
        }
    }

    /// The frame at the kiosk's time: the avatar's skinning palette and face, and, when `line`
    /// is given, the subtitle line written into it (and the byte range of the letter being
    /// spelled in it, empty when none).
    pub fn frame(
        &mut self,
        line: Option<&mut String>,
    ) -> Result<(&[Transform], &FaceWeights, Range<usize>), SignerError> {
        let t = self.kiosk.time();
        let mut mark = 0..0;
        let (plan, t) = match &self.plan {
            Some(p) => {
                if let Some(line) = line {
                    mark = subtitle_line_marked(
                        line,
                        self.kiosk.current().unwrap_or(""),
                        p,
                        &self.signer.lexicon,
                        t,
                    )
                    .unwrap_or(0..0);
                }
                (&p.plan, t)
            }
            None => {
                if let Some(line) = line {
                    line.clear();
                }
                (&self.empty, 0.0)
            }
        };
        let (palette, face) = self.signer.frame(plan, t)?;
        Ok((palette, face, mark))
    }
}
