//! The archive's motion on its avatar, as every front end (desktop player, phone app, benchmark)
//! plays it: text → plan through the lexicon, then per frame player (archive rig, with the
//! non-manual and life layers) → retarget → the avatar's skinning palette, and the face's
//! weights. GL-free; the renderer draws the palette and blends the face.
//!
//! The signer keeps a clock of its own ([`Signer::advance_clock`], [`Signer::set_clock`]): the
//! seconds the avatar has been on screen, which drive blinking and breathing (see
//! [`crate::life`]) while the plan's time stands still between messages.

use crate::avatar::AvatarError;
use crate::face::FaceWeights;
use crate::format::{Archive, ArchiveError};
use crate::lexicon::{Lexicon, LexiconError};
use crate::plan::{Plan, PlanOptions};
use crate::player::{Player, PlayerError};
use crate::retarget::Retarget;
use crate::skeleton::{skinning_palette, Transform, MAX_JOINTS};
use crate::text::{self, TextError, TextOptions, TextPlan};
use crate::Avatar;

#[derive(Debug, thiserror::Error)]
pub enum SignerError {
    #[error("the dictionary archive holds no avatar")]
    NoAvatar,
    #[error("the dictionary archive holds no lexicon")]
    NoLexicon,
    #[error("avatar: {0}")]
    Avatar(#[source] AvatarError),
    #[error("lexicon: {0}")]
    Lexicon(#[source] LexiconError),
    /// Reading the archive: its entries, or a clip decoded while planning or sampling.
    #[error(transparent)]
    Archive(#[from] ArchiveError),
    #[error(transparent)]
    Player(#[from] PlayerError),
    #[error("no joint of the dictionary's skeleton matches the avatar's")]
    NoJointMatches,
    /// Text → plan: segmentation or planning.
    #[error(transparent)]
    Text(#[from] TextError),
}

/// The archive's motion on the avatar: player (archive rig) → retarget → avatar palette.
pub struct Signer<'a> {
    pub archive: &'a Archive<'a>,
    pub lexicon: Lexicon<'a>,
    pub player: Player<'a>,
    pub avatar: Avatar,
    pub retarget: Retarget,
    /// How text becomes plan inputs (e.g. spelling words whose sign reviewers judged wrong).
    pub text_options: TextOptions,
    local: [Transform; MAX_JOINTS],
    world: [Transform; MAX_JOINTS],
    palette: [Transform; MAX_JOINTS],
    clock: f32,
}

impl<'a> Signer<'a> {
    /// Reads the avatar and the lexicon of `archive` (the avatar's bytes are dropped once decoded).
    pub fn new(archive: &'a Archive<'a>) -> Result<Signer<'a>, SignerError> {
        let bytes = archive.avatar_bytes()?.ok_or(SignerError::NoAvatar)?;
        let avatar = Avatar::decode(&bytes).map_err(SignerError::Avatar)?;
        let lexicon = archive.lexicon_bytes().ok_or(SignerError::NoLexicon)?;
        let lexicon = Lexicon::parse(lexicon).map_err(SignerError::Lexicon)?;
        let player = Player::new(archive, None)?;
        let retarget = Retarget::new(archive.skeleton(), &avatar.skeleton);
        if retarget.matched() == 0 {
            return Err(SignerError::NoJointMatches);
        }
        Ok(Signer {
            archive,
            lexicon,
            player,
            avatar,
            retarget,
            text_options: TextOptions::default(),
            local: [Transform::IDENTITY; MAX_JOINTS],
            world: [Transform::IDENTITY; MAX_JOINTS],
            palette: [Transform::IDENTITY; MAX_JOINTS],
            clock: 0.0,
        })
    }

    /// Text → plan, through the archive's lexicon (segmentation, synonyms, fingerspelling), with
    /// its display glosses (for the subtitle); the plan's clips are decoded into the cache.
    pub fn plan_glossed(&mut self, text: &str, speed: f32) -> Result<TextPlan, SignerError> {
        let options = PlanOptions {
            speed,
            ..PlanOptions::default()
        };
        let p = text::plan_text_with(
            &mut self.player,
            &self.lexicon,
            self.archive,
            text,
            &options,
            &self.text_options,
        )?;
        self.player.prepare(&p.plan)?;
        Ok(p)
    }

    /// Sample the plan on the archive's rig (local pose and face in the player), with the
    /// non-manual layer and the life layer at the signer's clock.
    pub fn sample(&mut self, plan: &Plan, t: f32) -> Result<(), SignerError> {
        self.player.pose_live(plan, t, self.clock)?;
        Ok(())
    }

    /// Moves the signer's clock on by `dt` seconds (negative and non-finite values count as 0).
    pub fn advance_clock(&mut self, dt: f32) {
        if dt.is_finite() && dt > 0.0 {
            self.clock += dt;
        }
    }

    /// Sets the signer's clock (a clock set back restarts the blink schedule).
    pub fn set_clock(&mut self, seconds: f32) {
        if seconds.is_finite() {
            self.clock = seconds;
        }
    }

    /// Seconds on the signer's clock.
    pub fn clock(&self) -> f32 {
        self.clock
    }

    /// Retarget the last sample onto the avatar and build its skinning palette.
    pub fn skin(&mut self) -> &[Transform] {
        let n = self.avatar.skeleton.len();
        self.retarget.apply(self.player.local(), &mut self.local);
        self.avatar
            .skeleton
            .local_to_world(&self.local[..n], &mut self.world[..n]);
        skinning_palette(
            &self.world[..n],
            &self.avatar.inverse_bind,
            &mut self.palette[..n],
        );
        &self.palette[..n]
    }

    /// The avatar's skinning palette at `t` seconds into `plan`.
    pub fn pose(&mut self, plan: &Plan, t: f32) -> Result<&[Transform], SignerError> {
        self.sample(plan, t)?;
        Ok(self.skin())
    }

    /// The palette [`Signer::skin`] built last.
    pub fn palette(&self) -> &[Transform] {
        &self.palette[..self.avatar.skeleton.len()]
    }

    /// The palette and the face at `t` seconds into `plan`: what a renderer draws each frame
    /// (`Renderer::set_face` takes the face, `Renderer::draw` the palette).
    pub fn frame(
        &mut self,
        plan: &Plan,
        t: f32,
    ) -> Result<(&[Transform], &FaceWeights), SignerError> {
        self.sample(plan, t)?;
        let n = self.skin().len();
        Ok((&self.palette[..n], self.player.face()))
    }

    /// The face's weights at the last sample ([`crate::face`] channel order, 0 … 1): the clips'
    /// face tracks, the plan's non-manual markers and the blinks.
    pub fn face(&self) -> &FaceWeights {
        self.player.face()
    }
}
