//! Why a bench could not run.

use crate::signer::SignerError;

/// Why a bench could not run.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    #[error("the dictionary has no clips")]
    NoClips,
    #[error("clip {index}: {source}")]
    Decode {
        index: usize,
        #[source]
        source: crate::format::ArchiveError,
    },
    #[error(transparent)]
    Signer(#[from] SignerError),
    #[error("renderer: {0}")]
    Renderer(#[from] crate::render::RenderError),
    #[error("the bench has {0} loops still to run")]
    Unfinished(usize),
}
