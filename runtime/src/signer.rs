//! The archive's motion on its avatar, as every front end (desktop player, phone app, benchmark)
//! plays it: text → plan through the lexicon, then per frame player (archive rig) → retarget →
//! the avatar's skinning palette. GL-free; the renderer draws the palette.

use crate::face::{FaceWeights, NEUTRAL_FACE};
use crate::format::{Archive, ArchiveError};
use crate::lexicon::Lexicon;
use crate::plan::{Plan, PlanOptions};
use crate::player::Player;
use crate::retarget::Retarget;
use crate::skeleton::{skinning_palette, Transform, MAX_JOINTS};
use crate::text::{self, TextPlan};
use crate::Avatar;

#[derive(Debug, thiserror::Error)]
pub enum SignerError {
    #[error("the dictionary archive holds no avatar")]
    NoAvatar,
    #[error("the dictionary archive holds no lexicon")]
    NoLexicon,
    #[error("avatar: {0}")]
    Avatar(String),
    #[error("lexicon: {0}")]
    Lexicon(String),
    #[error(transparent)]
    Archive(#[from] ArchiveError),
    #[error("{0}")]
    Player(String),
    #[error("no joint of the dictionary's skeleton matches the avatar's")]
    NoJointMatches,
}

/// The archive's motion on the avatar: player (archive rig) → retarget → avatar palette.
pub struct Signer<'a> {
    pub archive: &'a Archive<'a>,
    pub lexicon: Lexicon<'a>,
    pub player: Player<'a>,
    pub avatar: Avatar,
    pub retarget: Retarget,
    local: [Transform; MAX_JOINTS],
    world: [Transform; MAX_JOINTS],
    palette: [Transform; MAX_JOINTS],
    face: FaceWeights,
}

impl<'a> Signer<'a> {
    /// Reads the avatar and the lexicon of `archive` (the avatar's bytes are dropped once decoded).
    pub fn new(archive: &'a Archive<'a>) -> Result<Signer<'a>, SignerError> {
        let bytes = archive.avatar_bytes()?.ok_or(SignerError::NoAvatar)?;
        let avatar = Avatar::decode(&bytes).map_err(|e| SignerError::Avatar(e.to_string()))?;
        let lexicon = archive.lexicon_bytes().ok_or(SignerError::NoLexicon)?;
        let lexicon = Lexicon::parse(lexicon).map_err(|e| SignerError::Lexicon(e.to_string()))?;
        let player = Player::new(archive, None).map_err(|e| SignerError::Player(e.to_string()))?;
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
            local: [Transform::IDENTITY; MAX_JOINTS],
            world: [Transform::IDENTITY; MAX_JOINTS],
            palette: [Transform::IDENTITY; MAX_JOINTS],
            face: NEUTRAL_FACE,
        })
    }

    /// Text → plan, through the archive's lexicon (segmentation, synonyms, fingerspelling), with
    /// its display glosses (for the subtitle); the plan's clips are decoded into the cache.
    pub fn plan_glossed(&mut self, text: &str, speed: f32) -> Result<TextPlan, String> {
        let options = PlanOptions {
            speed,
            ..PlanOptions::default()
        };
        let p = text::plan_text(
            &mut self.player,
            &self.lexicon,
            self.archive,
            text,
            &options,
        )
        .map_err(|e| e.to_string())?;
        self.player.prepare(&p.plan).map_err(|e| e.to_string())?;
        Ok(p)
    }

    /// Sample the plan on the archive's rig (local pose in the player).
    pub fn sample(&mut self, plan: &Plan, t: f32) -> Result<(), String> {
        self.player
            .pose_at(plan, t)
            .map(|_| ())
            .map_err(|e| e.to_string())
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
    pub fn pose(&mut self, plan: &Plan, t: f32) -> Result<&[Transform], String> {
        self.sample(plan, t)?;
        Ok(self.skin())
    }

    /// The palette [`Signer::skin`] built last.
    pub fn palette(&self) -> &[Transform] {
        &self.palette[..self.avatar.skeleton.len()]
    }

    /// The palette and the face at `t` seconds into `plan`: what a renderer draws each frame
    /// (`Renderer::set_face` takes the face, `Renderer::draw` the palette).
    pub fn frame(&mut self, plan: &Plan, t: f32) -> Result<(&[Transform], &FaceWeights), String> {
        self.sample(plan, t)?;
        let n = self.skin().len();
        Ok((&self.palette[..n], &self.face))
    }

    /// The face's weights at the last sample ([`crate::face`] channel order). Neutral until
    /// clips and the planner carry face channels.
    pub fn face(&self) -> &FaceWeights {
        &self.face
    }
}
